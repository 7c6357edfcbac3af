# The synthetic sequences the suite renders at test time (640x360, 30 fps).
# Each is the CTest fixture seq_<name> in <build>/test_data/<name>; see
# fwslam_add_sequence_fixture in cmake/fwslam_helpers.cmake (renders with fw_synth).
fwslam_add_sequence_fixture(straight_clean  --preset straight --seconds 10 --no-jitter --seed 11)
# The same world and path as straight_clean (same seed), flown with flapping
# jitter, vibration and blur: a second flight over the first one's map (issue #17).
fwslam_add_sequence_fixture(straight_clean_jittered --preset straight --seconds 10 --seed 11)
fwslam_add_sequence_fixture(straight_flap6  --preset straight --seconds 10 --flap-hz 5.8:6.2 --seed 12)
fwslam_add_sequence_fixture(straight_flap8  --preset straight --seconds 10 --flap-hz 7.8:8.2 --seed 13)
fwslam_add_sequence_fixture(straight_flap10 --preset straight --seconds 10 --flap-hz 9.8:10.2 --seed 14)
# Bright and dark (30 % light) stretches of 2 s, flapping jitter on (issue #18).
fwslam_add_sequence_fixture(straight_dark_alternating --preset straight --width 640 --height 360 --seconds 12
                            --illumination dark-alternating --seed 21)
# Harder and physically plausible: the light falls to 5 % for 4 s and the
# camera's auto-exposure gain (up to 4x, lag 0.5 s) brings the image back up
# with its sensor noise amplified; when the light returns the frames are
# overexposed until the gain has come down.
fwslam_add_sequence_fixture(straight_dark_auto_exposure --preset straight --width 640 --height 360 --seconds 12
                            --illumination dark-alternating --dark-light 0.05 --dark-stretch 4 --auto-exposure 0.5
                            --auto-exposure-max-gain 4 --seed 21)
# Not fw_synth's default look (issue #18, the stabilizer on footage it was not
# tuned on): a wide, strongly distorted lens, a lower flight over denser
# buildings, and a flapping frequency drifting over 6-10 Hz within 6 s.
fwslam_add_sequence_fixture(wide_lens_drift --preset circle --seconds 8 --speed 20 --max-bank 45 --focal-ratio 0.55
                            --distortion -0.22:0.06:0.0005:-0.0004:-0.005 --flap-hz 6:10 --flap-drift-period 6
                            --altitude 16 --building-density 1.5 --seed 74)
fwslam_add_sequence_fixture(sharp_flap8     --preset sharp --width 640 --height 360 --seconds 10 --flap-hz 7.8:8.2 --seed 41)
# Issue #18 (scale): a low flight (22 m) pitched 20 deg down, so that the horizon
# enters the top of the frame with each wing beat, over clusters of 4-12 m
# buildings; 13 s, so that 10 s remain after a late initialization.
fwslam_add_sequence_fixture(low_horizon_towns --preset straight --seconds 13 --altitude 22 --camera-pitch 20
                            --building-height 4:12 --building-density 1.5 --building-clusters 25 --seed 31)
# The start of the ORB-SLAM3 comparison's jittered circle (1280x720, its speed and bank).
fwslam_add_sequence_fixture(circle_jitter_720 --preset circle --width 1280 --height 720 --seconds 1.2
                            --speed 25.8624 --max-bank 45 --seed 12)
# The same turning start (21.8 deg/s of yaw, flapping on) in looks that are not
# fw_synth's defaults (issue #18: another renderer initialized late on its
# circle): procedural textures unlike fw_synth's (tests/sequences/make_textures.py),
# another lens, camera pitch, altitude, flapping amplitude and fewer objects.
set(FWSLAM_OTHER_TEXTURES ${CMAKE_BINARY_DIR}/test_data/other_textures)
add_test(NAME make_other_textures
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_textures.py ${FWSLAM_OTHER_TEXTURES})
set_tests_properties(make_other_textures PROPERTIES FIXTURES_SETUP other_textures)
set(FWSLAM_OTHER_TEXTURE_ARGS --texture ${FWSLAM_OTHER_TEXTURES}/orchard.png ${FWSLAM_OTHER_TEXTURES}/blocks.png
                              ${FWSLAM_OTHER_TEXTURES}/mottled.png)
# A narrower, more distorted lens, 30 m up, 5 deg flapping pitch, 0.3x the objects.
fwslam_add_sequence_fixture(circle_jitter_720_narrow --preset circle --width 1280 --height 720 --seconds 1.2
                            --speed 25.8624 --max-bank 45 --seed 12 --focal-ratio 1.0 --distortion -0.22:0.05
                            --camera-pitch 35 --altitude 30 --objects 0.3 --flap-pitch 5 ${FWSLAM_OTHER_TEXTURE_ARGS})
# A wide lens, 18 m up, pitched 20 deg down (the horizon near the top of the frame).
fwslam_add_sequence_fixture(circle_jitter_720_wide --preset circle --width 1280 --height 720 --seconds 1.2
                            --speed 25.8624 --max-bank 45 --seed 12 --focal-ratio 0.55 --distortion -0.18:0.03
                            --camera-pitch 20 --altitude 18 ${FWSLAM_OTHER_TEXTURE_ARGS})
set_tests_properties(render_circle_jitter_720_narrow render_circle_jitter_720_wide
                     PROPERTIES FIXTURES_REQUIRED other_textures)
# A 240 m circle back to its start in 12 s (radius 38 m, bank 47 deg): loop
# closing must find and correct the loop (the 460 m comparison circle at
# 640x360 takes a minute per deterministic run).
fwslam_add_sequence_fixture(circle_loop --preset circle --seconds 12 --speed 20 --max-bank 50
                            --no-jitter --no-blur --seed 12)
# Its jittered twin (flapping, motor vibration, motion blur; another seed):
# the threaded loop test requires its loop (issue #18).
fwslam_add_sequence_fixture(circle_loop_jitter --preset circle --seconds 12 --speed 20 --max-bank 50 --seed 31)
# A figure eight (two 8 s circles of 120 m, the second turning the other way),
# jittered: it passes over its start at half time, then flies on over new
# ground; loop closing must find the crossing mid-flight (issue #18).
fwslam_add_sequence_fixture(figure8_jitter --preset figure8 --seconds 16 --speed 15 --max-bank 50 --seed 41)
# Issue #17 (map merging): 1.25 laps of the test circle (back over its start at
# 12 s, then on over the first quarter), flapping on, with 4.5 s of black
# frames after its first third: tracking is lost and a new map starts after
# the gap; it must be merged into the first one over the start.
fwslam_add_sequence_fixture(circle_gap_jitter --preset circle --seconds 15 --speed 20 --max-bank 50 --laps 1.25
                            --blackout 4:4.5 --seed 31)
