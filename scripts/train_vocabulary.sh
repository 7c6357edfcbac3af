#!/usr/bin/env bash
# Reproduces Vocabulary/fw_orb_vocab.bin bit for bit (see Vocabulary/README.md):
# installs the wallpaper corpus if missing, builds fw_synth and fw_vocab_train,
# renders the synthetic part of the corpus and trains.
# Usage: scripts/train_vocabulary.sh [OUTPUT]   (default: Vocabulary/fw_orb_vocab.bin)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/Vocabulary/fw_orb_vocab.bin}"
build="${FWSLAM_BUILD_DIR:-$root/build}"
corpus_package=plasma-workspace-wallpapers
corpus_version=4:5.27.5-2  # the version the committed file was trained on

status="$(dpkg-query -W -f='${Status}' "$corpus_package" 2>/dev/null || true)"
if [[ "$status" != "install ok installed" ]]; then
  sudo_cmd=()
  [[ "$(id -u)" == 0 ]] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "$corpus_package" >/dev/null
fi
installed="$(dpkg-query -W -f='${Version}' "$corpus_package")"
if [[ "$installed" != "$corpus_version" ]]; then
  echo "train_vocabulary: warning: $corpus_package $installed installed, the committed file used" \
       "$corpus_version; the output will differ" >&2
fi

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target fw_vocab_train fw_synth

# Synthetic part: one frame per second of 8 flights over 8 scenes, seeds
# 1000..1007, which no test or benchmark renders. Half with outdoor illumination.
corpus="$build/vocabulary_corpus"
rm -rf "$corpus"
mkdir -p "$corpus"
presets=(straight slight sharp circle straight slight sharp circle)
for i in "${!presets[@]}"; do
  seed=$((1000 + i))
  illumination=none
  ((i < 4)) || illumination=outdoor
  "$build/bin/fw_synth" --preset "${presets[$i]}" --fps 1 --seed "$seed" --illumination "$illumination" \
      --out "$corpus/$seed-${presets[$i]}-$illumination" >/dev/null
done

# The wallpapers' full-size images (contents/images*), not their small
# screenshot.* previews, then the rendered frames. fw_vocab_train sorts each
# folder's files and de-duplicates symbolic links itself.
shopt -s nullglob
LC_ALL=C
wallpapers=(/usr/share/wallpapers/*/contents/images*)
((${#wallpapers[@]})) || { echo "train_vocabulary: no images under /usr/share/wallpapers" >&2; exit 1; }
"$build/bin/fw_vocab_train" "${wallpapers[@]}" "$corpus" --out "$out" \
    --k 10 --levels 5 --features 40000 --seed 0 2> >(grep -v '^libpng warning' >&2)
sha256sum "$out"
