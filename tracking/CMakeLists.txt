# cw::tracking: device drivers, filtering and prediction (its own issue).
