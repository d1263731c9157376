# cw::calibration: camera and wall calibration with AprilTag displays (its own issue).
