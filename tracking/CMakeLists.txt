# cw::tracking: tracker devices on their own threads (DTrack, OpenTrack, SpaceMouse, AprilTag
# camera, replay), the lock-free hand-over to the render thread, filtering and prediction.
# Knows devices and time; never includes GL or CGAL.
cw_add_module(tracking
  SOURCES
    src/SampleBoard.cpp
    src/TrackerSpec.cpp
    src/Tracker.cpp
    src/OneEuroFilter.cpp
    src/TargetFilter.cpp
    src/UdpSocket.cpp
    src/UdpTrackerDevice.cpp
    src/DTrack.cpp
    src/DTrackWriter.cpp
    src/DTrackParser.cpp
    src/OpenTrack.cpp
    src/OpenTrackParser.cpp
    src/SpaceMouse.cpp
    src/HidApiSession.cpp
    src/HidRecording.cpp
    src/HidReportSource.cpp
    src/DeviceArrivals.cpp
    src/RescanSchedule.cpp
    src/UsbHotplug.cpp
    src/PlaybackClock.cpp
    src/Replay.cpp
    src/CameraModel.cpp
    src/AprilTagDetector.cpp
    src/AprilTagBody.cpp
    src/AprilTagTracker.cpp
  PUBLIC_DEPS cw::core glm::glm Threads::Threads
  PRECOMPILED_HEADERS
  PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::APRILTAG PkgConfig::HIDAPI PkgConfig::LIBUSB
    opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d
)
target_include_directories(cw_tracking SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
