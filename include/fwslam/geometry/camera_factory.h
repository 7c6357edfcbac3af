#pragma once
// The camera models a settings file can name, keyed by ORB-SLAM3's
// Camera.type values ("PinHole", "KannalaBrandt8"). Each model parses its own
// keys (its static Parse, a CameraParser) and describes itself
// (CameraModel::DescribeLens), so adding a model is its own file plus one
// Register line in BuiltIn() (src/geometry/camera_factory.cc). Tests and
// tools may register more models on a copy.

#include <map>
#include <set>
#include <string>

#include "fwslam/geometry/camera_keys.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

class CameraFactory {
 public:
  /// The models FW-ORB-SLAM ships, each registered explicitly.
  static CameraFactory BuiltIn();

  /// Adds a model under its Camera.type name; throws Error if the name is
  /// empty or already taken, or the parser is empty.
  void Register(const std::string& type, CameraParser parser);
  bool Knows(const std::string& type) const { return parsers_.count(type) != 0; }
  /// Every registered Camera.type, sorted.
  std::set<std::string> Types() const;
  /// The model's parser reads its keys; throws Error("unknown camera type
  /// 'X' (known: A, B)") for a type nobody registered.
  CameraBuilder Parse(const std::string& type, CameraKeys& keys) const;

 private:
  std::map<std::string, CameraParser> parsers_;
};

}  // namespace fwslam
