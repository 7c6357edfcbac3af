#pragma once
// Atlas: the set of maps, one of them active. Tracking starts a new map when it
// stays lost (or clears a map too small to keep); LoopClosing's MapMerging
// merges the active map into another one when they meet (Map::MergeInto, then
// RemoveMergedMap). All maps draw ids from one IdSource, so ids are unique
// across the Atlas (entities move between maps unchanged), and a restored map
// (RestoreMap) raises it past its ids.

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "fwslam/map/map.h"
#include "fwslam/map/map_data.h"

namespace fwslam {

class Atlas {
 public:
  /// Starts with one empty active map.
  explicit Atlas(const MapOptions& options = {});

  /// Creates an empty map, makes it active and returns it. Earlier maps stay.
  std::shared_ptr<Map> CreateNewMap();
  /// Builds a map from stored data (MapBuilder::Build with this Atlas's ids,
  /// whose counters then continue after the loaded ones, and options) and adds
  /// it; the active map stays. Throws Error for bad data or a map id in use.
  std::shared_ptr<Map> RestoreMap(const MapData& data);
  /// Loads stored maps into an Atlas that holds nothing but its empty start
  /// map: that map is dropped, every map of `maps` is restored (RestoreMap),
  /// the id counters are raised to at least `next`, and a new empty map (its
  /// id after the loaded ones) becomes active, where tracking starts. Throws
  /// Error when the Atlas already holds keyframes, or for bad data (the Atlas
  /// is then left with its empty start map only).
  void LoadMaps(const std::vector<MapData>& maps, const NextIds& next);
  /// The values the next ids will take (to be stored with the maps).
  NextIds PeekNextIds() const { return ids_->Peek(); }
  std::shared_ptr<Map> ActiveMap() const;
  /// Throws Error for an unknown id.
  void SetActiveMap(MapId id);
  std::shared_ptr<Map> GetMap(MapId id) const;
  /// By increasing id.
  std::vector<std::shared_ptr<Map>> GetAllMaps() const;
  size_t NumMaps() const;
  /// Removes a map that is not active (e.g. merged into another); throws
  /// Error for the active map or an unknown id.
  void EraseMap(MapId id);
  /// After Map::MergeInto(survivor): removes the merged (now empty) map and,
  /// when it was the active one, makes the survivor active, in one step (no
  /// caller sees an active map that is gone). Throws Error for an unknown id
  /// or a map that was not merged into `survivor`.
  void RemoveMergedMap(MapId merged, MapId survivor);
  /// Total keyframes over all maps.
  size_t NumKeyFrames() const;

 private:
  const MapOptions options_;
  const std::shared_ptr<IdSource> ids_;
  mutable std::mutex atlas_mutex_;
  std::map<MapId, std::shared_ptr<Map>> maps_;  ///< Guarded by atlas_mutex_.
  std::shared_ptr<Map> active_;                 ///< Guarded by atlas_mutex_.
};

}  // namespace fwslam
