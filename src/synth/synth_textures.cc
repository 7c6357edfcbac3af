#include "synth_textures.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fwslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kShift = 4;  // Sub-texel precision bits of the anti-aliased drawing calls.
constexpr double kShiftScale = 1 << kShift;

cv::Vec3b Jitter(const cv::Vec3b& c, double spread, SynthRandom* random) {
  const double k = random->Uniform(1.0 - spread, 1.0 + spread);
  return cv::Vec3b(cv::saturate_cast<uchar>(c[0] * k + random->Uniform(-8, 8)),
                   cv::saturate_cast<uchar>(c[1] * k + random->Uniform(-8, 8)),
                   cv::saturate_cast<uchar>(c[2] * k + random->Uniform(-8, 8)));
}

cv::Point Fixed(double x, double y) {
  return cv::Point(static_cast<int>(std::lround(x * kShiftScale)), static_cast<int>(std::lround(y * kShiftScale)));
}

void FillRotatedRect(cv::Mat* image, double cx, double cy, double w, double h, double angle,
                     const cv::Vec3b& colour) {
  const double c = std::cos(angle), s = std::sin(angle);
  cv::Point pts[4];
  const double du[4] = {-0.5, 0.5, 0.5, -0.5}, dv[4] = {-0.5, -0.5, 0.5, 0.5};
  for (int i = 0; i < 4; ++i) {
    const double x = du[i] * w, y = dv[i] * h;
    pts[i] = Fixed(cx + c * x - s * y, cy + s * x + c * y);
  }
  cv::fillConvexPoly(*image, pts, 4, cv::Scalar(colour[0], colour[1], colour[2]), cv::LINE_AA, kShift);
}

cv::Scalar ToScalar(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }

}  // namespace

cv::Mat NoiseField(cv::Size size, double feature_px, SynthRandom* random) {
  feature_px = std::max(1.0, feature_px);
  const int gw = static_cast<int>(std::ceil(size.width / feature_px)) + 3;
  const int gh = static_cast<int>(std::ceil(size.height / feature_px)) + 3;
  cv::Mat grid(gh, gw, CV_32F);
  for (int y = 0; y < gh; ++y) {
    float* row = grid.ptr<float>(y);
    for (int x = 0; x < gw; ++x) row[x] = static_cast<float>(random->Uniform(-1.0, 1.0));
  }
  cv::Mat big;
  const int bw = static_cast<int>(std::lround(gw * feature_px));
  const int bh = static_cast<int>(std::lround(gh * feature_px));
  cv::resize(grid, big, cv::Size(bw, bh), 0, 0, cv::INTER_CUBIC);
  const int ox = static_cast<int>(feature_px), oy = static_cast<int>(feature_px);
  return big(cv::Rect(std::min(ox, bw - size.width), std::min(oy, bh - size.height), size.width, size.height)).clone();
}

void ModulateLuminance(cv::Mat* image, double coarsest_px, double finest_px, double amplitude,
                       SynthRandom* random) {
  cv::Mat sum(image->size(), CV_32F, cv::Scalar(1.0));
  for (double f = coarsest_px; f >= finest_px; f *= 0.5) {
    cv::scaleAdd(NoiseField(image->size(), f, random), amplitude, sum, sum);
  }
  for (int y = 0; y < image->rows; ++y) {
    cv::Vec3b* px = image->ptr<cv::Vec3b>(y);
    const float* g = sum.ptr<float>(y);
    for (int x = 0; x < image->cols; ++x) {
      for (int c = 0; c < 3; ++c) px[x][c] = cv::saturate_cast<uchar>(px[x][c] * g[x]);
    }
  }
}

void ScatterShapes(cv::Mat* image, int count, double min_px, double max_px,
                   const std::vector<cv::Vec3b>& palette, SynthRandom* random) {
  for (int i = 0; i < count; ++i) {
    const double cx = random->Uniform(0, image->cols), cy = random->Uniform(0, image->rows);
    // Log-uniform sizes: as many small shapes per octave as large ones.
    const double size = min_px * std::pow(max_px / min_px, random->Uniform());
    const cv::Vec3b colour = Jitter(palette[random->Int(0, static_cast<int>(palette.size()) - 1)], 0.2, random);
    const int kind = random->Int(0, 2);
    if (kind == 0) {
      const cv::Size axes(static_cast<int>(size * 0.5 * kShiftScale),
                          static_cast<int>(size * random->Uniform(0.2, 0.5) * kShiftScale));
      cv::ellipse(*image, Fixed(cx, cy), axes, random->Uniform(0, 180), 0, 360, ToScalar(colour), cv::FILLED,
                  cv::LINE_AA, kShift);
    } else if (kind == 1) {
      FillRotatedRect(image, cx, cy, size, size * random->Uniform(0.3, 1.0), random->Uniform(0, kPi), colour);
    } else {
      const double a = random->Uniform(0, kPi);
      const int thickness = std::max(1, static_cast<int>(size * 0.12));
      cv::line(*image, Fixed(cx, cy), Fixed(cx + size * std::cos(a), cy + size * std::sin(a)), ToScalar(colour),
               thickness, cv::LINE_AA, kShift);
    }
  }
}

cv::Mat MakeGroundTexture(cv::Size size, double texel_m, const std::vector<cv::Mat>& photos,
                          SynthRandom* random) {
  const double m = 1.0 / texel_m;  // texels per metre
  // Land cover at 1/8 resolution (it is low-frequency), then upsampled.
  const cv::Size small((size.width + 7) / 8, (size.height + 7) / 8);
  const cv::Mat cover = NoiseField(small, 70.0 * m / 8, random);
  const cv::Mat soil = NoiseField(small, 25.0 * m / 8, random);
  const cv::Mat shade = NoiseField(small, 9.0 * m / 8, random);
  const cv::Vec3f grass(55, 125, 75), dry(95, 155, 165), dirt(75, 105, 140), dark(45, 95, 55);
  cv::Mat base_small(small, CV_8UC3);
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      const float a = 0.5f + 0.5f * cover.at<float>(y, x);
      const float b = std::clamp(soil.at<float>(y, x) * 1.5f - 0.3f, 0.0f, 1.0f);
      const float c = 0.5f + 0.5f * shade.at<float>(y, x);
      cv::Vec3f colour = (1 - a) * grass + a * dry;
      colour = (1 - b) * colour + b * dirt;
      colour = (1 - 0.3f * c) * colour + 0.3f * c * dark;
      base_small.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(colour[0]),
                                                 cv::saturate_cast<uchar>(colour[1]),
                                                 cv::saturate_cast<uchar>(colour[2]));
    }
  }
  cv::Mat ground;
  cv::resize(base_small, ground, size, 0, 0, cv::INTER_LINEAR);

  const double area_m2 = size.area() * texel_m * texel_m;
  const std::vector<cv::Vec3b> field_palette = {{60, 140, 90}, {90, 170, 180}, {70, 100, 130},
                                                {40, 110, 60}, {120, 150, 160}, {80, 130, 120}};
  // Fields, some ploughed in rows (strong repeated edges at one scale).
  const int fields = static_cast<int>(area_m2 / 1500.0);
  for (int i = 0; i < fields; ++i) {
    const double cx = random->Uniform(0, size.width), cy = random->Uniform(0, size.height);
    const double w = random->Uniform(10, 40) * m, h = random->Uniform(10, 40) * m, a = random->Uniform(0, kPi);
    const cv::Vec3b colour = Jitter(field_palette[random->Int(0, 5)], 0.15, random);
    FillRotatedRect(&ground, cx, cy, w, h, a, colour);
    if (random->Uniform() < 0.4) {
      const double spacing = random->Uniform(0.8, 2.0) * m;
      const cv::Vec3b row_colour = Jitter(colour, 0.25, random);
      for (double v = -h / 2 + spacing / 2; v < h / 2; v += spacing) {
        FillRotatedRect(&ground, cx - std::sin(a) * v, cy + std::cos(a) * v, w, spacing * 0.35, a, row_colour);
      }
    }
  }
  for (size_t i = 0; i < photos.size() && !photos.empty(); ++i) {
    const int pastes = std::max(1, static_cast<int>(area_m2 / 4000.0 / photos.size()));
    for (int k = 0; k < pastes; ++k) {
      const int w = std::min(size.width, static_cast<int>(random->Uniform(10, 30) * m));
      const int h = std::min(size.height, static_cast<int>(w * photos[i].rows / std::max(1, photos[i].cols)));
      if (w < 2 || h < 2) continue;
      const int x = random->Int(0, size.width - w), y = random->Int(0, size.height - h);
      cv::Mat resized;
      cv::resize(photos[i], resized, cv::Size(w, h), 0, 0, cv::INTER_AREA);
      resized.copyTo(ground(cv::Rect(x, y, w, h)));
    }
  }
  // Dirt paths: random walks a metre or so wide.
  const int paths = 1 + static_cast<int>(area_m2 / 8000.0);
  for (int i = 0; i < paths; ++i) {
    double x = random->Uniform(0, size.width), y = random->Uniform(0, size.height), a = random->Uniform(0, 2 * kPi);
    const cv::Vec3b colour = Jitter(cv::Vec3b(110, 140, 160), 0.1, random);
    const int thickness = std::max(1, static_cast<int>(random->Uniform(0.8, 1.6) * m));
    const int segments = random->Int(20, 60);
    for (int k = 0; k < segments; ++k) {
      a += random->Uniform(-0.35, 0.35);
      const double step = 3.0 * m;
      cv::line(ground, Fixed(x, y), Fixed(x + step * std::cos(a), y + step * std::sin(a)), ToScalar(colour), thickness,
               cv::LINE_AA, kShift);
      x += step * std::cos(a), y += step * std::sin(a);
    }
  }
  // Bushes in clumps: dark blobs of several sizes.
  const std::vector<cv::Vec3b> bush_palette = {{30, 70, 40}, {40, 90, 50}, {35, 80, 60}, {25, 60, 35}};
  const int clumps = static_cast<int>(area_m2 / 500.0);
  for (int i = 0; i < clumps; ++i) {
    const double cx = random->Uniform(0, size.width), cy = random->Uniform(0, size.height);
    const int count = random->Int(3, 12);
    for (int k = 0; k < count; ++k) {
      const double r = random->Uniform(0.3, 1.2) * m;
      const cv::Vec3b colour = Jitter(bush_palette[random->Int(0, 3)], 0.15, random);
      cv::ellipse(ground, Fixed(cx + random->Uniform(-4, 4) * m, cy + random->Uniform(-4, 4) * m),
                  cv::Size(static_cast<int>(r * kShiftScale), static_cast<int>(r * random->Uniform(0.6, 1.0) * kShiftScale)),
                  random->Uniform(0, 180), 0, 360, ToScalar(colour), cv::FILLED, cv::LINE_AA, kShift);
    }
  }
  // Scattered detail at many scales: stones, tufts, bare patches, debris.
  const std::vector<cv::Vec3b> detail_palette = {{45, 95, 55},  {65, 125, 75}, {90, 140, 150}, {60, 85, 110},
                                                 {125, 130, 130}, {150, 170, 180}, {35, 60, 45}};
  ScatterShapes(&ground, static_cast<int>(area_m2 / 2.5), 0.15 * m, 2.0 * m, detail_palette, random);
  // Roads: asphalt bands with dashed centre lines and edge lines.
  const int roads = 2 + static_cast<int>(area_m2 / 60000.0);
  for (int i = 0; i < roads; ++i) {
    const double cx = random->Uniform(0.2, 0.8) * size.width, cy = random->Uniform(0.2, 0.8) * size.height;
    const double a = random->Uniform(0, kPi), width = random->Uniform(5, 8) * m;
    const double len = 2.0 * std::hypot(size.width, size.height);
    const cv::Vec3b asphalt = Jitter(cv::Vec3b(88, 88, 92), 0.1, random);
    FillRotatedRect(&ground, cx, cy, len, width, a, asphalt);
    const double dx = std::cos(a), dy = std::sin(a);
    for (const double offset : {-0.45, 0.45}) {
      FillRotatedRect(&ground, cx - dy * offset * width, cy + dx * offset * width, len, 0.15 * m, a,
                      cv::Vec3b(215, 215, 215));
    }
    // Patches and cracks on the asphalt.
    const std::vector<cv::Vec3b> patch_palette = {{70, 70, 74}, {105, 105, 108}, {60, 62, 66}};
    for (int k = 0; k < static_cast<int>(len / m / 4.0); ++k) {
      const double s = random->Uniform(-len / 2, len / 2), o = random->Uniform(-0.4, 0.4) * width;
      FillRotatedRect(&ground, cx + dx * s - dy * o, cy + dy * s + dx * o, random->Uniform(0.3, 2.0) * m,
                      random->Uniform(0.2, 1.0) * m, a + random->Uniform(-0.5, 0.5),
                      Jitter(patch_palette[random->Int(0, 2)], 0.1, random));
    }
    const double dash = 3.0 * m, period = 8.0 * m;
    for (double s = -len / 2; s < len / 2; s += period) {
      FillRotatedRect(&ground, cx + dx * s, cy + dy * s, dash, 0.15 * m, a, cv::Vec3b(225, 225, 225));
    }
  }
  ModulateLuminance(&ground, 8.0 * m, 2.0 * m, 0.06, random);
  // Grass-scale grain: stronger fine octaves.
  ModulateLuminance(&ground, 1.0 * m, 2.0, 0.08, random);
  return ground;
}

cv::Mat MakeFacadeTexture(double texel_m, SynthRandom* random) {
  const double m = 1.0 / texel_m;
  const int size = 512;
  const std::vector<cv::Vec3b> walls = {{170, 190, 205}, {150, 150, 150}, {70, 80, 150}, {210, 215, 215},
                                        {120, 140, 160}};
  cv::Mat image(size, size, CV_8UC3, ToScalar(Jitter(walls[random->Int(0, 4)], 0.1, random)));
  ModulateLuminance(&image, 4.0 * m, 2.0, 0.05, random);
  const double floor_h = random->Uniform(2.9, 3.6) * m, spacing = random->Uniform(2.4, 3.6) * m;
  const double win_w = random->Uniform(0.35, 0.6) * spacing, win_h = random->Uniform(0.4, 0.55) * floor_h;
  const cv::Vec3b glass(70, 55, 45), frame = Jitter(cv::Vec3b(225, 225, 225), 0.1, random);
  for (double y = 0.25 * floor_h; y + win_h < size; y += floor_h) {
    for (double x = 0.3 * spacing; x + win_w < size; x += spacing) {
      cv::rectangle(image, Fixed(x - 2, y - 2), Fixed(x + win_w + 2, y + win_h + 2), ToScalar(frame), cv::FILLED,
                    cv::LINE_AA, kShift);
      const cv::Vec3b pane = Jitter(glass, 0.5, random);
      cv::rectangle(image, Fixed(x, y), Fixed(x + win_w, y + win_h), ToScalar(pane), cv::FILLED, cv::LINE_AA,
                    kShift);
      cv::line(image, Fixed(x + win_w / 2, y), Fixed(x + win_w / 2, y + win_h), ToScalar(frame), 1, cv::LINE_AA,
               kShift);
    }
  }
  return image;
}

cv::Mat MakeRoofTexture(double texel_m, SynthRandom* random) {
  const double m = 1.0 / texel_m;
  const std::vector<cv::Vec3b> roofs = {{90, 90, 95}, {60, 70, 140}, {120, 120, 115}, {50, 55, 60}};
  cv::Mat image(512, 512, CV_8UC3, ToScalar(Jitter(roofs[random->Int(0, 3)], 0.1, random)));
  const std::vector<cv::Vec3b> items = {{200, 200, 200}, {110, 60, 40}, {40, 40, 45}, {150, 150, 140}};
  ScatterShapes(&image, 40, 0.5 * m, 3.0 * m, items, random);
  ModulateLuminance(&image, 6.0 * m, 2.0, 0.06, random);
  return image;
}

cv::Mat MakeFoliageTexture(double texel_m, SynthRandom* random) {
  const double m = 1.0 / texel_m;
  cv::Mat image(256, 256, CV_8UC3, ToScalar(Jitter(cv::Vec3b(45, 105, 60), 0.15, random)));
  const std::vector<cv::Vec3b> leaves = {{25, 70, 35}, {60, 140, 85}, {35, 90, 50}, {80, 160, 120}};
  ScatterShapes(&image, 900, 0.1 * m, 0.8 * m, leaves, random);
  ModulateLuminance(&image, 2.0 * m, 2.0, 0.1, random);
  return image;
}

cv::Mat MakeBarkTexture(double texel_m, SynthRandom* random) {
  cv::Mat image(256, 64, CV_8UC3, ToScalar(Jitter(cv::Vec3b(50, 70, 95), 0.1, random)));
  const std::vector<cv::Vec3b> bark = {{30, 45, 60}, {70, 90, 110}};
  ScatterShapes(&image, 120, 0.05 / texel_m, 0.4 / texel_m, bark, random);
  return image;
}

cv::Mat MakePoleTexture(double texel_m, SynthRandom* random) {
  cv::Mat image(256, 32, CV_8UC3, ToScalar(Jitter(cv::Vec3b(165, 165, 160), 0.1, random)));
  const double band = 0.5 / texel_m;
  for (double y = random->Uniform(0, 2 * band); y < image.rows; y += 4 * band) {
    cv::rectangle(image, Fixed(0, y), Fixed(image.cols, y + band), cv::Scalar(40, 40, 45), cv::FILLED, cv::LINE_AA,
                  kShift);
  }
  return image;
}

}  // namespace fwslam
