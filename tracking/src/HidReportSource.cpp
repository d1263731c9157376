#include "HidReportSource.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>
#include <thread>

#include <hidapi.h>

#include <cw/core/Error.h>

namespace cw::tracking::detail {
namespace {

std::string hexId(HidId id) {
    char text[16];
    std::snprintf(text, sizeof text, "%04x:%04x", id.vendorId, id.productId);
    return text;
}

std::string knownIdList(const HidSelector& selector) {
    std::string list;
    for (const HidId id : selector.knownIds) {
        if (!list.empty()) list += ' ';
        list += hexId(id);
    }
    return list;
}

bool isKnown(const HidSelector& selector, const hid_device_info& info) {
    return std::any_of(selector.knownIds.begin(), selector.knownIds.end(), [&](HidId id) {
        return id.vendorId == info.vendor_id && id.productId == info.product_id;
    });
}

/// The path of the device to open, or "" when none matches. A device with several HID
/// interfaces (receivers, the Enterprise's keyboard part) lists each; the multi-axis controller
/// (generic desktop page 0x01, usage 0x08) is preferred, else the first known one.
std::string findDevicePath(const HidSelector& selector) {
    hid_device_info* const list = hid_enumerate(0, 0);
    std::string fallback, preferred;
    for (const hid_device_info* info = list; info; info = info->next) {
        if (!isKnown(selector, *info) || !info->path) continue;
        if (selector.serial && narrowHidString(info->serial_number) != *selector.serial) continue;
        if (fallback.empty()) fallback = info->path;
        if (info->usage_page == 0x01 && info->usage == 0x08) {
            preferred = info->path;
            break;
        }
    }
    hid_free_enumeration(list);
    return preferred.empty() ? fallback : preferred;
}

std::optional<unsigned> readSysfsNumber(const std::filesystem::path& file) {
    std::ifstream in(file);
    unsigned value = 0;
    if (!(in >> value)) return std::nullopt;
    return value;
}

}  // namespace

std::optional<UsbLocation> usbLocationOfHidraw(const std::filesystem::path& devicePath,
                                               const std::filesystem::path& sysRoot) {
    const std::string name = devicePath.filename().string();
    if (name.rfind("hidraw", 0) != 0) return std::nullopt;
    std::error_code error;
    // .../usbB/B-P/B-P:C.I/VVVV:PPPP:VVVV:PPPP.NNNN: the hid device's parent is a USB interface
    // (it has bInterfaceNumber) and that one's parent the USB device. A Bluetooth device's parent
    // is an hci connection instead, even when the adapter itself sits on the USB.
    const std::filesystem::path hidDevice =
        std::filesystem::canonical(sysRoot / "class/hidraw" / name / "device", error);
    if (error) return std::nullopt;
    const std::filesystem::path usbInterface = hidDevice.parent_path();
    if (!std::filesystem::exists(usbInterface / "bInterfaceNumber", error)) return std::nullopt;
    const std::filesystem::path usbDevice = usbInterface.parent_path();
    const std::optional<unsigned> bus = readSysfsNumber(usbDevice / "busnum");
    const std::optional<unsigned> address = readSysfsNumber(usbDevice / "devnum");
    if (!bus || !address || *bus > 255 || *address > 255) return std::nullopt;
    return UsbLocation{static_cast<std::uint8_t>(*bus), static_cast<std::uint8_t>(*address)};
}

std::unique_ptr<LiveHidSource> LiveHidSource::open(const HidSelector& selector) {
    HidApiSession session = HidApiSession::acquire();
    std::string path;
    if (selector.path) {
        path = *selector.path;
    } else {
        path = findDevicePath(selector);
        if (path.empty())
            throw Error("no " + selector.deviceKind + (selector.serial ? " with serial " + *selector.serial : "") +
                        " found (known ids: " + knownIdList(selector) + ")");
    }
    hid_device* const device = hid_open_path(path.c_str());
    if (!device)
        throw Error("cannot open " + selector.deviceKind + " " + path + ": " + narrowHidString(hid_error(nullptr)) +
                    " (permissions of the hidraw node?)");
    return std::unique_ptr<LiveHidSource>(new LiveHidSource(std::move(session), device, usbLocationOfHidraw(path)));
}

LiveHidSource::~LiveHidSource() { hid_close(m_device); }

HidRead LiveHidSource::read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, const Clock&) {
    const int timeout_ms = static_cast<int>(std::clamp<std::chrono::milliseconds::rep>(timeout.count(), 0, 60'000));
    const int length = hid_read_timeout(m_device, buffer.data(), buffer.size(), timeout_ms);
    if (length < 0) return {HidRead::Status::Lost, 0, std::nullopt};
    if (length == 0) return {HidRead::Status::Timeout, 0, std::nullopt};
    return {HidRead::Status::Report, static_cast<std::size_t>(length), std::nullopt};
}

RecordedHidSource::RecordedHidSource(std::shared_ptr<const std::vector<HidRecord>> records, double speed)
    : m_records(std::move(records)), m_clock(speed) {}

HidRead RecordedHidSource::read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, const Clock& clock) {
    if (m_next == m_records->size()) return {HidRead::Status::Finished, 0, std::nullopt};
    if (!m_clock.started())
        m_clock.start(m_records->empty() ? 0.0 : static_cast<double>(m_records->front().time_us) * 1e-6, clock.now_s());
    const HidRecord& record = (*m_records)[m_next];
    const double due_s = m_clock.dueAt(static_cast<double>(record.time_us) * 1e-6);
    if (!waitForDue(clock, due_s, std::chrono::steady_clock::now() + timeout))
        return {HidRead::Status::Timeout, 0, std::nullopt};
    ++m_next;
    const std::size_t length = std::min(buffer.size(), record.report.size());
    std::copy_n(record.report.begin(), length, buffer.begin());
    return {HidRead::Status::Report, length, record.time_us};
}

}  // namespace cw::tracking::detail
