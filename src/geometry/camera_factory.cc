#include "fwslam/geometry/camera_factory.h"

#include "fwslam/core/error.h"
#include "fwslam/core/quoted.h"
#include "fwslam/geometry/kannala_brandt_camera.h"

namespace fwslam {

CameraFactory CameraFactory::BuiltIn() {
  CameraFactory factory;
  factory.Register("PinHole", &PinholeRadTanCamera::Parse);
  factory.Register("KannalaBrandt8", &KannalaBrandt8Camera::Parse);
  return factory;
}

void CameraFactory::Register(const std::string& type, CameraParser parser) {
  if (type.empty()) throw Error("CameraFactory: empty camera type");
  if (!parser) throw Error("CameraFactory: no parser for camera type '" + type + "'");
  if (!parsers_.emplace(type, std::move(parser)).second) {
    throw Error("CameraFactory: camera type '" + type + "' is registered twice");
  }
}

std::set<std::string> CameraFactory::Types() const {
  std::set<std::string> types;
  for (const auto& entry : parsers_) types.insert(entry.first);
  return types;
}

CameraBuilder CameraFactory::Parse(const std::string& type, CameraKeys& keys) const {
  const auto it = parsers_.find(type);
  if (it == parsers_.end()) {
    std::string known;
    for (const std::string& name : Types()) known += (known.empty() ? "" : ", ") + name;
    throw Error("unknown camera type '" + Quoted(type) + "' (known: " + known + ")");
  }
  return it->second(keys);
}

}  // namespace fwslam
