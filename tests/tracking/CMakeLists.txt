# Tracking: the hand-over, filters and fault rules (cw_tracking_tests), the UDP protocol drivers
# against spec-conforming packets (cw_tracking_udp_tests), the SpaceMouse and replay drivers
# against recorded byte streams and files (cw_tracking_input_tests), and the AprilTag head
# tracker against synthetic and real images (cw_tracking_apriltag_tests).
cw_add_test_executable(cw_tracking_tests
  SOURCES SampleBoardTest.cpp TrackerSpecTest.cpp TrackerTest.cpp OneEuroFilterTest.cpp TargetFilterTest.cpp
  DEPS cw::tracking
)
cw_add_test_executable(cw_tracking_udp_tests
  SOURCES DTrackTest.cpp OpenTrackTest.cpp
  DEPS cw::tracking
)
cw_add_test_executable(cw_tracking_input_tests
  SOURCES SpaceMouseTest.cpp SpaceMouseHotplugTest.cpp ReplayTest.cpp
  DEPS cw::tracking
)
# The hot-plug tests drive the driver's private news (DeviceArrivals) and report sources in src/ on purpose.
target_include_directories(cw_tracking_input_tests PRIVATE ${PROJECT_SOURCE_DIR}/tracking/src)
cw_add_test_executable(cw_tracking_apriltag_tests
  SOURCES AprilTagTrackerTest.cpp AprilTagRealImagesTest.cpp CameraModelTest.cpp SyntheticTagImage.cpp
  DEPS cw::tracking PkgConfig::APRILTAG opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
)
target_include_directories(cw_tracking_apriltag_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
