#pragma once
// Procedural textures with corners at several scales: multi-octave value
// noise plus random rectangles, blobs and lines. All deterministic.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "synth_random.h"

namespace fwslam {

/// Smooth noise in [-1, 1] with features about `feature_px` texels wide.
cv::Mat NoiseField(cv::Size size, double feature_px, SynthRandom* random);

/// Multiplies a BGR image by 1 + sum of noise octaves (feature sizes in texels
/// from `coarsest_px` halving down to `finest_px`, amplitude `amplitude` each).
void ModulateLuminance(cv::Mat* image, double coarsest_px, double finest_px, double amplitude,
                       SynthRandom* random);

/// Scatters `count` small anti-aliased shapes (ellipses, rotated rectangles,
/// short lines) of sizes in [min_px, max_px] texels, colours near `palette`.
void ScatterShapes(cv::Mat* image, int count, double min_px, double max_px,
                   const std::vector<cv::Vec3b>& palette, SynthRandom* random);

/// Ground texture (BGR) of the given size: land-cover patches, fields,
/// roads with markings, scattered detail. `texel_m` sets physical scales.
/// `photos` (optional) are pasted as large fields.
cv::Mat MakeGroundTexture(cv::Size size, double texel_m, const std::vector<cv::Mat>& photos,
                          SynthRandom* random);

/// 512x512-ish facade with windows on floors, given the texel spacing (m).
cv::Mat MakeFacadeTexture(double texel_m, SynthRandom* random);
cv::Mat MakeRoofTexture(double texel_m, SynthRandom* random);
cv::Mat MakeFoliageTexture(double texel_m, SynthRandom* random);
cv::Mat MakeBarkTexture(double texel_m, SynthRandom* random);
cv::Mat MakePoleTexture(double texel_m, SynthRandom* random);

}  // namespace fwslam
