# The synthetic sequences the suite renders at test time (640x360, 30 fps).
# Each is the CTest fixture seq_<name> in <build>/test_data/<name>; see
# fwslam_add_sequence_fixture in cmake/fwslam_helpers.cmake (renders with fw_synth).
fwslam_add_sequence_fixture(straight_clean  --preset straight --seconds 10 --no-jitter --seed 11)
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
                            --altitude 16 --buildings 1.5 --seed 74)
fwslam_add_sequence_fixture(sharp_flap8     --preset sharp --width 640 --height 360 --seconds 10 --flap-hz 7.8:8.2 --seed 41)
# The start of the ORB-SLAM3 comparison's jittered circle (1280x720, its speed and bank).
fwslam_add_sequence_fixture(circle_jitter_720 --preset circle --width 1280 --height 720 --seconds 1.2
                            --speed 25.8624 --max-bank 45 --seed 12)
# A 240 m circle back to its start in 12 s (radius 38 m, bank 47 deg): loop
# closing must find and correct the loop (the 460 m comparison circle at
# 640x360 takes a minute per deterministic run).
fwslam_add_sequence_fixture(circle_loop --preset circle --seconds 12 --speed 20 --max-bank 50
                            --no-jitter --no-blur --seed 12)
