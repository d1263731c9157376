#pragma once
/// \file
/// The 3Dconnexion SpaceMouse family (SpaceNavigator, SpaceExplorer, SpacePilot, SpaceMouse
/// Pro / Wireless / Compact / Enterprise, ...) read through hidapi's hidraw backend, or played
/// back from a recorded report stream through the same decoder.
///
///     auto tracker = Tracker::open("spacemouse", {});   // the first known device plugged in
///     if (auto puck = tracker->latest(kSpaceMouseTarget))
///         fly(puck->axes[0], puck->axes[1], puck->axes[2]);    // tx, ty, tz in [-1, 1]
///
/// Specs:
///   - `spacemouse`: the first device with a known id (knownSpaceMouseModels()) that hid_enumerate finds;
///   - `spacemouse?serial=SERIAL`: the known device with this USB serial number;
///   - `spacemouse?path=/dev/hidrawN`: this hidraw node (its id is not checked);
///   - `spacemouse:FILE[?speed=1|2.5|max]`: plays a recorded report stream (format below) at its
///     recorded pace (`speed` times faster; `max`: as fast as possible) and then finishes;
///   - any of them `&record=FILE`: also writes every report read into FILE (same format).
///
/// Samples: target kSpaceMouseTarget, hasPose false, axisCount 6, axes = tx, ty, tz, rx, ry, rz in
/// [-1, 1] (raw / kSpaceMouseFullScale, clamped), buttons = bit i for button i (the HID button
/// report's little-endian bitmask, bits past 31 dropped), frame = running count of samples,
/// deviceTime_s = the recorded time on playback, NaN live. One sample per motion or button report,
/// carrying the whole state.
///
/// Axes, in the *puck frame*: right-handed, x to the user's right, y up, z toward the user (the
/// OpenGL eye convention; pushing the cap away from you gives tz < 0, lifting it ty > 0, twisting
/// it counter-clockwise seen from above ry > 0). The raw HID axes are x right, y toward the user,
/// z down (the HID multi-axis convention, right-handed): spacenavd maps them to its output with
/// axis map {0, 2, 1, 3, 5, 4} and inversion {0, 1, 1, 0, 1, 1} (FreeSpacenav/spacenavd
/// src/cfgfile.c, applied in src/event.c), and libspnav's spnav_posrot_moveobj (src/util.c)
/// negates z and rz of that for OpenGL, which composes to ours: tx = x, ty = -z, tz = y, rx = rx,
/// ry = -rz, rz = ry. The Linux kernel passes the raw values through unchanged (hid-lg.c only
/// turns the SpaceNavigator's relative axes absolute, LG_RDESC_REL_ABS). Rotations are taken to
/// follow the right-hand rule about the raw axes, as spacenavd's identical treatment of both
/// triples implies.
///
/// Recorded report stream (`.cwhid`), all integers little-endian:
///
///     "CWHID1\n"                                   7 bytes of magic
///     per report: u32 length (<= 4096)             the report's bytes, report id first
///                 u64 t_us                         microseconds since the recording started,
///                                                  never decreasing
///                 length bytes                     the report as hid_read() returned it

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking {

/// The target every SpaceMouse sample is published under.
inline constexpr std::string_view kSpaceMouseTarget = "spacemouse";
/// Raw axis value that maps to 1: the range measured on the devices (OCCT's
/// WNT_HIDSpaceMouse.cxx, pyspacemouse: +-350). Larger raw values clamp to +-1.
inline constexpr double kSpaceMouseFullScale = 350.0;

/// A USB id the driver opens without being told a path.
struct SpaceMouseModel {
    std::uint16_t vendorId;
    std::uint16_t productId;
    std::string_view name;
};
/// The known models (Logitech-era 0x046d and 3Dconnexion 0x256f ids).
std::span<const SpaceMouseModel> knownSpaceMouseModels() noexcept;

/// The state the reports build up: axes in the puck frame (see the file comment) and buttons.
struct SpaceMouseState {
    std::array<float, 6> axes{};  ///< tx, ty, tz, rx, ry, rz in [-1, 1]
    std::uint32_t buttons = 0;
};

/// What one report was.
enum class SpaceMouseReport {
    Translation,  ///< report 1, 7 bytes: int16 x, y, z
    Rotation,     ///< report 2, 7 bytes: int16 rx, ry, rz
    Motion,       ///< report 1, 13 bytes (newer devices): translation and rotation together
    Buttons,      ///< report 3, 2 or more bytes: the button bitmask
    Unknown,      ///< another report id (LEDs, battery, ...): ignored
    Truncated,    ///< a known id with fewer bytes than its longest form (or an empty report)
    Malformed,    ///< a known id with more bytes than its longest form
};

/// The pure decoder: HID input reports (report id first, as hid_read() returns them) in, state
/// out. Not thread-safe; one per device.
class SpaceMouseDecoder {
public:
    /// How many reports of each kind were decoded, indexed by SpaceMouseReport.
    using Counts = std::array<std::uint64_t, 7>;

    /// Applies `report` to the state; a Truncated, Malformed or Unknown report leaves it alone.
    SpaceMouseReport decode(std::span<const std::uint8_t> report) noexcept;

    const SpaceMouseState& state() const noexcept { return m_state; }
    const Counts& counts() const noexcept { return m_counts; }
    std::uint64_t count(SpaceMouseReport kind) const noexcept { return m_counts[static_cast<std::size_t>(kind)]; }
    /// Back to rest (all axes 0, no buttons), as a freshly plugged device is; the counts stay.
    void resetState() noexcept { m_state = {}; }

private:
    SpaceMouseState m_state;
    Counts m_counts{};
};

/// Makes the device for a `spacemouse` spec (see the file comment); never null. Throws cw::Error
/// with a one-line message for unknown or conflicting options, a bad speed, or a recording that
/// cannot be read (missing, bad magic, a record past the end of the file). A device that is not
/// plugged in is no error here: its open() throws cw::Error "no SpaceMouse found (known ids:
/// ...), waiting for one to be plugged in (USB hot-plug)" and the tracker retries when libusb
/// reports a known id arriving (and every few seconds besides); where libusb cannot watch (no
/// /dev/bus/usb), the message ends
/// "retrying every 0.5 s (no USB hot-plug: WHY)" and the tracker retries by interval. A read error
/// or libusb reporting the open device gone (unplugged) makes poll() publish one sample at rest,
/// so nothing keeps moving, and return PollStatus::Lost.
std::unique_ptr<TrackerDevice> makeSpaceMouseDevice(const TrackerSpec& spec);

}  // namespace cw::tracking
