%YAML:1.0
# FW-ORB-SLAM settings reference: every key the system reads, with its type,
# unit, range and default. This file is itself valid and loads as is (a
# 640x480 pinhole camera); keys shown commented out are alternatives or
# optional.
#
# The file is OpenCV FileStorage YAML with ORB-SLAM3's flat dotted keys, and
# ORB-SLAM3 monocular settings files are read unchanged, in either key style:
#   - old style (no File.version): the lens keys are Camera.fx, Camera.k1, ...
#   - File.version: "1.0": the lens keys are Camera1.fx, Camera1.k1, ...
# Everything else (Camera.width, Camera.fps, ORBextractor.*, ...) is spelled
# the same in both styles.
#
# All problems (missing required key, wrong type, value out of range) are
# reported together in one error naming the file and each key. The sections
# of the SLAM threads (System, Tracking, LocalMapping, LoopClosing, ORBmatcher)
# name every field of their options struct: the key is the field's name in
# camelCase (Tracking.motionModelRadiusPx is motion_model_radius_px). Keys that
# nothing reads are reported as warnings ("unknown key 'X' is ignored"),
# except these ORB-SLAM3 keys, which are ignored quietly because a monocular
# system without viewer does not use them:
#   Viewer.*  System.thFarPoints
#   Camera2.*  Camera.bf  Camera.lappingBegin  Camera.lappingEnd
#   Camera.lappingBegin2  Camera.lappingEnd2  Camera1.overlappingBegin
#   Camera1.overlappingEnd  Stereo.*  ThDepth  DepthMapFactor  RGBD.*  LEFT.*
#   RIGHT.*  Tlr  Trl  Tbc  IMU.*  InsertKFsWhenLost

#------------------------------------------------------------------------------
# Camera
#------------------------------------------------------------------------------
# File.version: quoted string, optional. "1.0" selects the Camera1.* lens keys; any
# other value is an error. Absent: old style (Camera.* lens keys).
File.version: "1.0"

# Camera.type: string, "PinHole" or "KannalaBrandt8". Required with
# File.version "1.0"; optional in the old style (default "PinHole", as in
# ORB-SLAM2 files, which have no such key).
Camera.type: "PinHole"

# Focal lengths and principal point, pixels, of the images as stored on disk
# (before any resize). Required. fx, fy in [1, 1e6]; cx in [0, Camera.width],
# cy in [0, Camera.height]. Pixel (0, 0) is the centre of the top-left pixel.
Camera1.fx: 500.0
Camera1.fy: 500.0
Camera1.cx: 319.5
Camera1.cy: 239.5

# PinHole distortion, OpenCV's radial-tangential model (k1, k2, p1, p2, k3).
# k1, k2, p1, p2: all four or none (none: no distortion; a partial set is an
# error). k3: optional, default 0.
Camera1.k1: 0.0
Camera1.k2: 0.0
Camera1.p1: 0.0
Camera1.p2: 0.0
Camera1.k3: 0.0

# KannalaBrandt8 (equidistant fisheye, as cv::fisheye) distortion instead:
# with Camera.type: "KannalaBrandt8", k1..k4, all four or none (none: the pure
# equidistant model theta_d = theta). p1/p2 are not read.
#Camera1.k1: 0.0
#Camera1.k2: 0.0
#Camera1.k3: 0.0
#Camera1.k4: 0.0

# Size of the images on disk, pixels. Required, in [1, 100000]. Frames of
# another size are an error.
Camera.width: 640
Camera.height: 480

# Resize the frames before processing (the intrinsics are scaled to match, as
# u' = (u + 0.5) s - 0.5 for cv::resize's centre-aligned sampling; ORB-SLAM3
# scales by s alone, 0.5 (1 - s) px apart). Optional, in [1, 100000]; either
# may be given alone, the other side then keeps its size. Default: no resize.
#Camera.newWidth: 320
#Camera.newHeight: 240
# Old-style alternative: one factor for both sides, in [0.01, 4]; cannot be
# combined with Camera.newWidth/newHeight. Default 1.
#Camera.imageScale: 0.5

# Frame rate, frames per second, in [0.1, 10000]. Optional, default 30 (with
# a warning). Times the frames of sequences that carry no timestamps.
Camera.fps: 30

# Colour order of the frames: 1 RGB, 0 BGR (OpenCV's order, which the
# sequence reader delivers). Optional, default 0. Grey images ignore it.
Camera.RGB: 0

#------------------------------------------------------------------------------
# ORB extractor (ORB-SLAM3's keys and defaults)
#------------------------------------------------------------------------------
# Keypoints per image, in [1, 1000000]. Default 1000.
ORBextractor.nFeatures: 1000
# Scale step between pyramid levels, in (1, 2]. Default 1.2.
ORBextractor.scaleFactor: 1.2
# Pyramid levels, in [1, 16]. Default 8.
ORBextractor.nLevels: 8
# FAST thresholds (grey-level differences), in [1, 255], minThFAST <=
# iniThFAST. The image is divided in a grid; each cell is tried with
# iniThFAST first and with minThFAST where that finds no corner. Lower both
# for low-contrast images. Defaults 20 and 7.
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7

#------------------------------------------------------------------------------
# System (FW-ORB-SLAM's own)
#------------------------------------------------------------------------------
# Run tracking and local mapping in one thread, one step per frame, so that a
# run is repeatable bit for bit (0/1 or true/false). Default 0: the threaded
# ORB-SLAM3 architecture.
System.deterministic: 0
# Seed of every random choice (RANSAC, sampling), integer >= 0. Default 0.
System.seed: 0
# Give tracking the inter-frame rotation estimated by the stabilizer as its
# motion prior instead of the constant-velocity model alone (0/1). Default 1.
System.useStabilizerRotationPrior: 1
# Run the preprocessing front-end in a thread of its own, one frame ahead of
# tracking (0/1): the same frames one frame later, with the front-end off the
# tracking thread's critical path. Default 1: at a live camera's pace it keeps
# 1280x720 at 30 FPS where one thread falls behind; offline (both cores busy
# either way) it changes neither speed nor accuracy measurably.
System.pipelinePreprocessing: 1
# Run ORB extraction in a thread of its own, one frame ahead of tracking (0/1):
# the same features one frame later; with pipelinePreprocessing the tracking
# thread only tracks. Default 1, for the same reason.
System.pipelineExtraction: 1
# The frames come from a live camera at its frame rate (0/1); mono_fw
# --realtime, which replays a sequence so, sets it. While the frames fall
# behind the camera (a frame over 100 ms late, until one is under 33 ms late)
# tracking then makes fewer keyframes (Tracking's 0.7 instead of ORB-SLAM3's
# 0.9 of the reference keyframe's points), so that local mapping leaves the
# camera-rate threads the CPU; threaded mode only. Default 0.
System.liveCamera: 0
# Nice increment (0-19) of the local mapping and loop closing threads: the
# threads running at the camera's rate (tracking, the front-end) get the cores
# first and the mapper the CPU left, all the time (liveCamera only while
# behind, at less cost in accuracy; README, "Benchmarks"). Default 0: offline
# the front-end always has a frame to work on and a niced mapper maps too few
# keyframes (the 1280x720 bar circles lose track).
System.backgroundThreadNice: 0
# ORB-SLAM3's atlas keys, with our own file format (mono_fw --load-map and
# --save-map win over them): the maps of this atlas file are loaded before the
# first frame (the first frames relocalize into any of them), and all maps are
# saved to the other file after the run (also when stopped by Ctrl-C). A path
# as given; empty: none. ORB-SLAM3 appends ".osa"; we do not, and its files
# are not ours. Defaults "" (none).
System.LoadAtlasFromFile: ""
# Track against the loaded maps only (0/1; ORB-SLAM3's localization mode, mono_fw
# --localization): no initialization, no keyframe, nothing of the maps changed;
# where the map is out of view the pose is visual odometry from the last frames
# until relocalization finds the map again. Default 0.
System.localizationOnly: 0
System.SaveAtlasToFile: ""

#------------------------------------------------------------------------------
# LoopClosing (FW-ORB-SLAM's own; needs the vocabulary)
#------------------------------------------------------------------------------
# Detect loops by bag of words and correct them (Sim(3) + pose graph) (0/1).
# Default 1.
LoopClosing.enable: 1
# No loop is searched while the map has fewer keyframes (>= 3; default 10),
# nor within this many keyframes after a correction (>= 0; default 10).
LoopClosing.minMapKeyFrames: 10
LoopClosing.minKeyFramesSinceLoop: 10
# A candidate is verified on a window: the keyframe and its best
# covisibleChecks covisibles (>= 0; default 3), each matched to the candidate's
# neighbourhood. It passes when consistentKeyFrames - 1 confirmations (>= 1;
# default 3) come from window keyframes verified on at least
# covisibleMinMatches points of their own (>= 1; default 20) where the window's
# anchor puts them, from earlier keyframes that found the candidate's
# covisibility group, or from the next keyframes verifying it where it
# predicts them (a hypothesis, dropped after hypothesisMaxFailures consecutive
# failures, >= 1; default 2). A verified window keyframe whose pose differs
# from the anchor's prediction by more than windowMaxRotationDeg degrees
# ([0, 180]; default 2) or whose centre is more than windowMaxShiftRatio x the
# median depth of its matched points away (>= 0; default 0.05) rejects the
# candidate.
LoopClosing.consistentKeyFrames: 3
LoopClosing.covisibleChecks: 3
LoopClosing.covisibleMinMatches: 20
LoopClosing.windowMaxRotationDeg: 2.0
LoopClosing.windowMaxShiftRatio: 0.05
LoopClosing.hypothesisMaxFailures: 2
# Without a PnP pose from BoW matches, the map's own pose of the keyframe is
# the first estimate; its first guided search reaches as far as a drift of
# this fraction of the path since the loop keyframe moves a point at the
# scene's median depth ([0, 1]; 0: off; default 0.02).
LoopClosing.priorDriftRatio: 0.02
# Keyframe-to-map BoW matching: every keypoint of each window keyframe against
# the points of the candidate and its best verifyCovisibles covisibles (>= 0;
# default 5), nearest/second ratio in (0, 1] (default 0.75), and the 2D-3D
# matches a window keyframe needs before a PnP pose is tried (>= 3; default 12).
LoopClosing.bowNNRatio: 0.75
LoopClosing.minBowMatches: 12
LoopClosing.verifyCovisibles: 5
# The first pose by EPnP in RANSAC: samples (default 100), inlier bound on the
# whitened squared reprojection error (chi-square 2 dof 99 %, default 9.21;
# its square root is the level-0 pixel bound) and PnP inliers to keep it
# (4..minBowMatches; default 8; also the least the window's anchor keeps).
LoopClosing.ransacIterations: 100
LoopClosing.chi2Threshold: 9.21
LoopClosing.minPnPInliers: 8
# Guided matching of the candidate's neighbourhood under that pose: radius
# factor (x the pyramid level's scale, level-0 pixels; default 10), the
# inliers a window keyframe's refined pose keeps to count as verified (>= 1;
# default 10), and the inliers the anchor and the window keyframes agreeing
# with it keep together to accept the loop (>= minPnPInliers; default 40).
LoopClosing.searchRadiusFactor: 10
LoopClosing.minMemberInliers: 10
LoopClosing.minTotalMatches: 40
# The loop's scale is the median depth ratio (current map over loop side) of
# the verified matches whose keypoint, or else the nearest keypoint within
# scalePairRadius x the image width ([0, 0.5]; 0: the same keypoint only;
# default 0.02), has a point of its own, over the window and the hypothesis'
# earlier sightings: at least this many (>= 1; default 12).
LoopClosing.minScalePairs: 12
LoopClosing.scalePairRadius: 0.02
# Besides the database's candidates, the old keyframe nearest to where the map
# puts the keyframe is verified: within nearbyDistanceRatio x the keyframe's
# median scene depth (>= 0; 0: off; default 0.5), looking within
# nearbyMaxAngleDeg degrees of its optical axis ([0, 180]; default 30), not
# connected to its covisibles.
LoopClosing.nearbyDistanceRatio: 0.5
LoopClosing.nearbyMaxAngleDeg: 30
# The loop may move the keyframe's camera centre by at most this fraction of
# the path travelled since the loop keyframe (> 0; default 0.2): repeated
# textures make wrong places match too, and they jump by far more than drift.
LoopClosing.maxDriftRatio: 0.2
# Radius factor of the fusion of the loop side's points into the corrected
# keyframes (default 4).
LoopClosing.fuseRadiusFactor: 4
# Covisibility edges of at least this weight (shared points) join the
# essential graph (default 100); LM iterations of the pose graph (default 20).
LoopClosing.essentialMinWeight: 100
LoopClosing.poseGraphIterations: 20
# Full bundle adjustment after the pose graph, in the loop thread while
# mapping goes on (0/1; default 1), and its LM iterations (default 10).
LoopClosing.globalBA: 1
LoopClosing.globalBAIterations: 10
# Keyframes waiting for loop closing (threaded mode): integer, > 0. Default 8.
# (LoopClosing refreshes covisibility connections with
# LocalMapping.covisibilityMinWeight; its thread's nice is System.backgroundThreadNice.)
LoopClosing.queueCapacity: 8

#------------------------------------------------------------------------------
# MapMerging (ORB-SLAM3's welding, in the loop thread; needs the vocabulary)
#------------------------------------------------------------------------------
# When the active map reaches ground another map of the Atlas holds (after a
# stretch where tracking was lost, or a flight that started away from a loaded
# map), the active map is merged into the other one: LoopClosing's place
# recognition and verification (its keys above) without the drift bound, then
# the active map moved by the Sim(3), the seam's duplicated points fused, a
# welding BA and the essential graph. ORB-SLAM3 has no switch (0/1; default 1).
MapMerging.enable: 1
# The seam on each side: the keyframe and at most this many of its best
# covisibles (>= 1; default 15).
MapMerging.windowKeyFrames: 15
# LM iterations of the welding BA over the active map's seam keyframes and
# their points, the other map fixed (>= 1; default 10).
MapMerging.weldBAIterations: 10

#------------------------------------------------------------------------------
# Tracking (ORB-SLAM3's tracking thread; include/fwslam/slam/slam_options.h)
#------------------------------------------------------------------------------
# Keypoints a frame needs to start or complete the monocular initialization:
# integer, count, > 0. Default 100.
Tracking.initMinFeatures: 100
# Initialization matches needed to try a two-view reconstruction (ORB-SLAM:
# 100): integer, count, > 0. Default 60.
Tracking.initMinMatches: 60
# Consecutive frames below initMinMatches before the initial frame is replaced:
# integer, frames, >= 0. Default 3.
Tracking.initMaxMatchFailures: 3
# Search window of the initialization matcher: number, px, > 0. Default 100.0.
Tracking.initWindowPx: 100.0
# Frames an initial frame is kept before it is replaced: integer, frames, > 0.
# Default 30.
Tracking.initMaxFrames: 30
# Points the initial map must keep after its full BA: integer, count, > 0.
# Default 50.
Tracking.initMinMapPoints: 50
# LM iterations of the initial full BA: integer, count, > 0. Default 20.
Tracking.initBaIterations: 20
# Retry an ambiguous (planar) homography with the fundamental model: boolean
# (0/1). Default 1.
Tracking.initFundamentalFallback: 1
# Motion-model projection search radius (ORB-SLAM mono: 15): number, level-0 px,
# > 0. Default 15.0.
Tracking.motionModelRadiusPx: 15.0
# Below this the motion-model search is retried with twice the radius: integer,
# count, >= 0. Default 20.
Tracking.motionModelMinMatches: 20
# Motion-only BA inliers for a frame-to-frame track: integer, count, > 0.
# Default 10.
Tracking.minPoseInliers: 10
# Reference-keyframe projection search radius factor: number, x level scale, >
# 0. Default 6.0.
Tracking.referenceRadiusFactor: 6.0
# The same in RECENTLY_LOST (the coasting pose drifts): number, x level scale, >
# 0. Default 12.0.
Tracking.recoveryReferenceRadiusFactor: 12.0
# Local-map projection search radius factor: number, x level scale, > 0. Default
# 1.0.
Tracking.localMapRadiusFactor: 1.0
# The same after RECENTLY_LOST and for the frames registered after
# initialization: number, x level scale, > 0. Default 3.0.
Tracking.recoveredRadiusFactor: 3.0
# Inliers after local-map tracking to call a frame tracked: integer, count, > 0.
# Default 30.
Tracking.localMapMinInliers: 30
# Local-map size cap (ORB-SLAM: 80): integer, keyframes, > 0. Default 80.
Tracking.maxLocalKeyframes: 80
# Best covisibles added to the local map per local keyframe: integer, keyframes,
# >= 0. Default 10.
Tracking.localNeighboursPerKeyframe: 10
# Time in RECENTLY_LOST before a new map is started: number, s, >= 0. Default
# 1.0.
Tracking.recentlyLostSeconds: 1.0
# A lost map this small is reset instead of kept: integer, keyframes, >= 0.
# Default 5.
Tracking.resetMaxKeyframes: 5
# Insert a keyframe at least this often when tracking weakens: number, s, > 0.
# Default 1.0.
Tracking.maxKeyframeIntervalS: 1.0
# Insert a keyframe when the tracked inliers fall below this fraction of the
# reference keyframe's points: number, fraction, (0, 1]. Default 0.9.
Tracking.refRatio: 0.9
# refRatio while a live camera's frames fall behind (System.liveCamera): number,
# fraction, (0, 1]. Default 0.7.
Tracking.behindCameraRefRatio: 0.7
# ... and at least this many inliers remain: integer, count, >= 0. Default 15.
Tracking.keyframeMinInliers: 15
# Standard deviation of the stabilizer's rotation prior: number, rad, > 0.
# Default 0.01.
Tracking.poseSigmaRotationPriorRad: 0.01
# Scale self-check (issue #18): at each keyframe its speed and median scene
# depth (map units) over the last window are compared with the window before:
# number, s, > 0. Default 2.0.
Tracking.scaleCheckWindowS: 2.0
# Both falling below 1 - this (or rising above its inverse) is a scale
# collapse, reported in stats.json and by mono_fw: number, fraction, (0, 1).
# Default 0.2.
Tracking.scaleCheckMaxChange: 0.2
# A map shrinking so within this time of its initialization is dropped and
# initialized again; an older or a growing one (a launch speeds up while it
# climbs) is only reported (0: only report): number, s, >= 0. Default 10.0.
Tracking.scaleCheckResetWithinS: 10.0
# Reference-keyframe tracking by BoW: nearest/second-nearest ratio (ORB-SLAM:
# 0.7): number, ratio, (0, 1]. Default 0.7.
Tracking.bowReferenceNnRatio: 0.7
# ... and matches needed before the pose is optimized (ORB-SLAM: 15): integer,
# count, > 0. Default 15.
Tracking.bowReferenceMinMatches: 15
# Relocalization BoW ratio per candidate keyframe (ORB-SLAM: 0.75): number,
# ratio, (0, 1]. Default 0.75.
Tracking.relocNnRatio: 0.75
# ... and BoW matches needed to try PnP (ORB-SLAM: 15): integer, count, >= 4.
# Default 15.
Tracking.relocMinBowMatches: 15
# Relocalization candidates tried per frame, best BoW groups first: integer,
# count, > 0. Default 10.
Tracking.relocMaxCandidates: 10
# EPnP RANSAC iterations of relocalization (ORB-SLAM: 300): integer, count, > 0.
# Default 300.
Tracking.relocPnpIterations: 300
# ... and its confidence (ORB-SLAM: 0.99): number, probability, (0, 1). Default
# 0.99.
Tracking.relocPnpConfidence: 0.99
# ... and its inlier bound (chi-square 95 % at pyramid level 2): number,
# undistorted px, > 0. Default 3.5.
Tracking.relocPnpReprojectionPx: 3.5
# PnP inliers to keep a candidate (ORB-SLAM: 10): integer, count, >= 4. Default
# 10.
Tracking.relocPnpMinInliers: 10
# Motion-only BA inliers below which a candidate is dropped at once (ORB-SLAM:
# 10): integer, count, (0, Tracking.relocMinInliers]. Default 10.
Tracking.relocMinOptimizedInliers: 10
# Inliers after optimization to accept a relocalization (ORB-SLAM: 50): integer,
# count, >= relocMinOptimizedInliers, relocRefineMinInliers. Default 50.
Tracking.relocMinInliers: 50
# Wide projection search of the candidate's local map, radius factor: number, x
# level scale, > 0. Default 3.0.
Tracking.relocSearchRadiusFactor: 3.0
# Narrow search radius factor, run when the wide one ends with more than
# relocRefineMinInliers but too few: number, x level scale, > 0. Default 1.0.
Tracking.relocRefineRadiusFactor: 1.0
# ... its threshold: integer, count, <= Tracking.relocMinInliers. Default 30.
Tracking.relocRefineMinInliers: 30

#------------------------------------------------------------------------------
# LocalMapping (include/fwslam/slam/slam_options.h; the thread's nice is
# System.backgroundThreadNice)
#------------------------------------------------------------------------------
# Shared points for a covisibility edge (ORB-SLAM: 15); LoopClosing uses the
# same: integer, points, > 0. Default 15.
LocalMapping.covisibilityMinWeight: 15
# Best covisibles triangulated against (ORB-SLAM mono: 20): integer, keyframes,
# > 0. Default 20.
LocalMapping.triangulationNeighbours: 20
# Skip neighbours with baseline / median depth below this: number, ratio, >= 0.
# Default 0.01.
LocalMapping.minBaselineDepthRatio: 0.01
# Triangulate only rays with cos(parallax) below this: number, cosine, (0, 1).
# Default 0.9998.
LocalMapping.maxParallaxCos: 0.9998
# Chi-square bound (2 dof, 95 %) on |e|^2 / sigma^2 of a new point: number, chi-
# square, > 0. Default 5.991.
LocalMapping.reprojectionChi2: 5.991
# Allowed mismatch of distance ratio and level ratio, times the scale factor:
# number, factor, >= 1. Default 1.5.
LocalMapping.scaleConsistencyFactor: 1.5
# Recent points found in fewer of the frames that saw them are erased: number,
# fraction, [0, 1]. Default 0.25.
LocalMapping.cullingFoundRatio: 0.25
# ... as are those with fewer observations cullingCheckAge keyframes after
# creation: integer, count, >= 0. Default 3.
LocalMapping.cullingMinObservations: 3
# Keyframes after creation when the observation count is checked: integer,
# keyframes, < LocalMapping.cullingWatchAge. Default 2.
LocalMapping.cullingCheckAge: 2
# Keyframes after creation when a point stops being a recent one: integer,
# keyframes, > cullingCheckAge. Default 3.
LocalMapping.cullingWatchAge: 3
# First-order neighbours searched for duplicates: integer, keyframes, >= 0.
# Default 20.
LocalMapping.fuseNeighbours: 20
# Their best covisibles added to the search: integer, keyframes, >= 0. Default
# 5.
LocalMapping.fuseSecondNeighbours: 5
# Fuse projection radius factor: number, x level scale, > 0. Default 3.0.
LocalMapping.fuseRadiusFactor: 3.0
# Free keyframes of local BA: the new keyframe and its best covisibles up to
# this many: integer, keyframes, > 0. Default 30.
LocalMapping.localBaMaxKeyframes: 30
# LM iterations of local BA: integer, count, > 0. Default 5.
LocalMapping.localBaIterations: 5
# Local BA stops once an iteration lowers the cost by less than this fraction
# (Ceres' function_tolerance): number, fraction, >= 0. Default 1e-4.
LocalMapping.localBaFunctionTolerance: 1e-4
# LM iterations after removing outliers: integer, count, >= 0. Default 10.
LocalMapping.localBaRefineIterations: 10
# ... run only when more than this fraction of the observations are outliers:
# number, fraction, [0, 1). Default 0.01.
LocalMapping.localBaRefineMinOutlierFraction: 0.01
# A keyframe is culled when this fraction of its points ...: number, fraction,
# (0, 1]. Default 0.9.
LocalMapping.redundantRatio: 0.9
# ... is seen by this many other keyframes at a similar scale: integer,
# keyframes, > 0. Default 3.
LocalMapping.redundantObservers: 3
# Keyframes waiting for mapping (threaded mode): integer, keyframes, > 0.
# Default 8.
LocalMapping.queueCapacity: 8
# Threads of local BA; 1 whatever is set when System.deterministic: integer,
# threads, > 0. Default 1.
LocalMapping.ceresThreads: 1

#------------------------------------------------------------------------------
# ORBmatcher (descriptor matching guided by geometry; include/fwslam/matching/orb_matcher.h)
#------------------------------------------------------------------------------
# Hamming distance accepted by projection searches with a pose prior (ORB-SLAM's
# TH_HIGH): integer, bits of 256, [lowThreshold, 256]. Default 100.
ORBmatcher.highThreshold: 100
# Stricter distance for fuse, triangulation and initialization (ORB-SLAM's
# TH_LOW): integer, bits of 256, [0, highThreshold]. Default 50.
ORBmatcher.lowThreshold: 50
# Local-map search: best below this times the second best at the same level:
# number, ratio, (0, 1]. Default 0.8.
ORBmatcher.nnRatio: 0.8
# Triangulation and initialization: best/second ratio: number, ratio, (0, 1].
# Default 0.9.
ORBmatcher.pairNnRatio: 0.9
# Reject matches whose keypoint-angle change disagrees with the dominant one:
# boolean (0/1). Default 1.
ORBmatcher.checkOrientation: 1
# A secondary orientation bin survives if it holds this fraction of the top bin:
# number, fraction, [0, 1]. Default 0.1.
ORBmatcher.rotationSecondaryRatio: 0.1
# Largest angle between the viewing ray and the point's mean normal: number,
# deg, (0, 180]. Default 60.0.
ORBmatcher.maxViewingAngleDeg: 60.0
# The point's distance range is widened by these factors: lower: number, factor,
# (0, 1]. Default 0.8.
ORBmatcher.minDistanceMargin: 0.8
# ... and upper: number, factor, >= 1. Default 1.2.
ORBmatcher.maxDistanceMargin: 1.2
# Local-map search: views with cosine to the normal above this count as frontal:
# number, cosine, (0, 1]. Default 0.998.
ORBmatcher.frontalViewCos: 0.998
# Base search radius of frontal views: number, level-0 px, > 0. Default 2.5.
ORBmatcher.frontalRadiusPx: 2.5
# Base search radius of oblique views: number, level-0 px, > 0. Default 4.0.
ORBmatcher.obliqueRadiusPx: 4.0
# Fuse: chi-square bound (2 dof, 95 %) in units of the keypoint's level
# variance: number, chi-square, > 0. Default 5.991.
ORBmatcher.fuseChi2: 5.991
# Triangulation: chi-square bound (1 dof, 95 %) of the point-to-epipolar-line
# distance: number, chi-square, > 0. Default 3.841.
ORBmatcher.epipolarChi2: 3.841
# Triangulation: keypoints closer than this to the epipole are skipped: number,
# px x level scale, >= 0. Default 10.0.
ORBmatcher.epipoleMinDistancePx: 10.0
# Triangulation: free keypoints per bucket of the epipolar search, on average:
# number, keypoints, > 0. Default 2.0.
ORBmatcher.triangulationKeypointsPerCell: 2.0

#------------------------------------------------------------------------------
# Stabilizer.* and Enhancer.* (the preprocessing front-end)
#------------------------------------------------------------------------------
# Absent keys take these defaults, with both stages enabled; the stage headers
# in include/fwslam/preprocess/ explain each option (paper Sec. III.B-C).
# Stabilizer (FFT video stabilization, Eqs. 1-8): on/off (0/1).
Stabilizer.enable: 1
# Farneback flow on a grey copy this many pixels wide, [32, 4096].
Stabilizer.flow_width: 160
# Phase-correlation start for the flow (large flapping motion), 0/1.
Stabilizer.flow_global_init: 1
# Normalise exposure before the flow, 0/1.
Stabilizer.flow_normalize_exposure: 1
# Farneback pyramid levels [1, 8], window [3, 63] px, iterations [1, 20].
Stabilizer.flow_levels: 2
Stabilizer.flow_window: 15
Stabilizer.flow_iterations: 2
# Grid of flow samples for the rotation fit, [3, 200] each.
Stabilizer.grid_cols: 24
Stabilizer.grid_rows: 14
# Samples with less texture than this (grey levels/px) are dropped, [0, 255].
Stabilizer.min_texture: 2.0
# Huber threshold of the robust rotation fit, px, (0, 100].
Stabilizer.huber_px: 1.0
# Frames of look-ahead (0 = causal), [0, 60].
Stabilizer.lookahead_frames: 3
# Sliding window of the path filter, s, [0.2, 30].
Stabilizer.window_s: 2.0
# Band searched for the flapping frequency, Hz.
Stabilizer.band_low_hz: 4.0
Stabilizer.band_high_hz: 15.0
# Window of the spectral cross-check, s, [0.2, 30].
Stabilizer.spectrum_window_s: 3.0
# Below this oscillation amplitude (deg) there is no flapping, [0, 45].
Stabilizer.min_flap_amplitude_deg: 0.15
# Spectral peak must exceed the band's median this many times, [1, 1e6].
Stabilizer.min_peak_ratio: 6.0
# Harmonics of the flapping frequency fitted locally and taken out of the path
# before the filter, [0, 10] (0 = none); half-span of each local fit in
# flapping periods, [1, 20] (flapping_harmonics.h). Default 0 (off): 2 halves
# the jitter left, but a sharp-turn flight then initializes on a low-parallax
# start whose scale collapses (docs/benchmarks.md, 2026-12-22).
Stabilizer.flap_harmonics: 0
Stabilizer.flap_harmonics_periods: 2.0
# Cutoff f_c override, Hz (0 = the flapping estimate, Eqs. 6-7).
Stabilizer.cutoff_hz: 0.0
# Cutoff when no flapping is detected, and before the first estimate, Hz.
Stabilizer.no_flapping_cutoff_hz: 12.0
Stabilizer.warmup_cutoff_hz: 4.0
# Largest correction rotation applied, deg, (0, 89].
Stabilizer.max_correction_deg: 10.0
# Step of the coarse grid the remap is built on, px, [1, 256].
Stabilizer.map_grid_step: 16
# Erosion of the valid-pixel mask, px, [0, 100].
Stabilizer.mask_erosion: 3
# Enhancer (local adaptive contrast enhancement, Eqs. 9-12): on/off (0/1).
Enhancer.enable: 1
# Local block size, px, [3, 1001] (129 covers ORB's coarsest descriptor patch,
# 31 * 1.2^7 px, so that the gain is nearly constant over each descriptor: see
# contrast_enhancer.h for why the default stays 33); working downscale of the
# statistics, [1, 16].
Enhancer.block_size: 33
Enhancer.downscale: 4
# Gain scale of alpha (0, 100] and its cutoff beta [1, 100] (Eq. 11).
Enhancer.gain: 1.5
Enhancer.beta: 3.0
# Reference and minimum local standard deviation, grey levels.
Enhancer.min_reference_std: 24.0
Enhancer.min_local_std: 2.0
# Gain limited so mean +- this many local sigmas stays inside 0..255, (0, 10].
Enhancer.headroom_sigmas: 2.0
# Mean brightness target (grey levels) and how far to lift towards it [0, 1]
# (0 gives Eq. 11 exactly).
Enhancer.mean_target: 110.0
Enhancer.mean_lift: 0.5
# Guided filter (Eq. 12): radius px [0, 100], epsilon (0, 1].
Enhancer.guided_radius: 4
Enhancer.guided_eps: 0.0004
# CIELAB a/b colour balance (Eqs. 13-14): on/off, strength [0, 1],
# lightness weight [0, 1].
Enhancer.color_balance: 1
Enhancer.color_balance_strength: 0.9
Enhancer.color_balance_lightness_weight: 0.5
