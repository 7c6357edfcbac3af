#include "fwslam/map/atlas.h"

#include <string>

#include "fwslam/core/error.h"
#include "fwslam/map/map_builder.h"

namespace fwslam {

Atlas::Atlas(const MapOptions& options) : options_(options), ids_(std::make_shared<IdSource>()) {
  options_.Check();
  CreateNewMap();
}

std::shared_ptr<Map> Atlas::CreateNewMap() {
  auto map = std::make_shared<Map>(ids_->NextMapId(), ids_, options_);
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  maps_.emplace(map->Id(), map);
  active_ = map;
  return map;
}

std::shared_ptr<Map> Atlas::RestoreMap(const MapData& data) {
  {
    std::lock_guard<std::mutex> lock(atlas_mutex_);
    if (maps_.count(data.id)) throw Error("Atlas: map " + std::to_string(data.id.value()) + " already exists");
  }
  std::shared_ptr<Map> map = MapBuilder::Build(data, ids_, options_);
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  // Checked again: another thread may have added that id while we built.
  if (!maps_.emplace(map->Id(), map).second) {
    throw Error("Atlas: map " + std::to_string(data.id.value()) + " already exists");
  }
  return map;
}

void Atlas::LoadMaps(const std::vector<MapData>& maps, const NextIds& next) {
  if (NumKeyFrames() != 0) throw Error("Atlas: maps can only be loaded before the first keyframe");
  std::map<MapId, std::shared_ptr<Map>> previous;
  {
    std::lock_guard<std::mutex> lock(atlas_mutex_);
    previous.swap(maps_);
  }
  try {
    for (const MapData& data : maps) RestoreMap(data);
  } catch (...) {
    std::lock_guard<std::mutex> lock(atlas_mutex_);
    maps_.swap(previous);
    throw;
  }
  ids_->EnsureAtLeast(next);
  CreateNewMap();
}

std::shared_ptr<Map> Atlas::ActiveMap() const {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  return active_;
}

void Atlas::SetActiveMap(MapId id) {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  const auto it = maps_.find(id);
  if (it == maps_.end()) throw Error("Atlas: no map " + std::to_string(id.value()));
  active_ = it->second;
}

std::shared_ptr<Map> Atlas::GetMap(MapId id) const {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  const auto it = maps_.find(id);
  if (it == maps_.end()) throw Error("Atlas: no map " + std::to_string(id.value()));
  return it->second;
}

std::vector<std::shared_ptr<Map>> Atlas::GetAllMaps() const {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  std::vector<std::shared_ptr<Map>> maps;
  for (const auto& [id, map] : maps_) maps.push_back(map);
  return maps;
}

size_t Atlas::NumMaps() const {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  return maps_.size();
}

void Atlas::EraseMap(MapId id) {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  const auto it = maps_.find(id);
  if (it == maps_.end()) throw Error("Atlas: no map " + std::to_string(id.value()));
  if (it->second == active_) throw Error("Atlas: cannot erase the active map " + std::to_string(id.value()));
  maps_.erase(it);
}

void Atlas::RemoveMergedMap(MapId merged, MapId survivor) {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  const auto merged_it = maps_.find(merged);
  const auto survivor_it = maps_.find(survivor);
  if (merged_it == maps_.end() || survivor_it == maps_.end()) {
    throw Error("Atlas: no map " + std::to_string((merged_it == maps_.end() ? merged : survivor).value()));
  }
  if (merged_it->second->MergedInto() != survivor_it->second) {
    throw Error("Atlas: map " + std::to_string(merged.value()) + " was not merged into map " +
                std::to_string(survivor.value()));
  }
  if (active_ == merged_it->second) active_ = survivor_it->second;
  maps_.erase(merged_it);
}

size_t Atlas::NumKeyFrames() const {
  size_t total = 0;
  for (const std::shared_ptr<Map>& map : GetAllMaps()) total += map->NumKeyFrames();
  return total;
}

}  // namespace fwslam
