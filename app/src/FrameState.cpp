#include "FrameState.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include <cw/core/Error.h>

namespace cw::app {
namespace {

constexpr std::uint32_t kMagic = 0x32534643;  // "CFS2": citywall frame state, version 2 (comfort stereo)
constexpr std::size_t kFixedBytes = 391;
constexpr std::size_t kLandmarkBytes = 28;

class Writer {
public:
    explicit Writer(std::size_t size) { m_bytes.reserve(size); }
    void u8(std::uint8_t v) { m_bytes.push_back(v); }
    void u32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) m_bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    void u64(std::uint64_t v) {
        for (int i = 0; i < 8; ++i) m_bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
    void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
    void text(const std::string& s, std::size_t size) {
        const std::size_t used = std::min(s.size(), size - 1);
        m_bytes.insert(m_bytes.end(), s.begin(), s.begin() + static_cast<std::ptrdiff_t>(used));
        m_bytes.insert(m_bytes.end(), size - used, 0);
    }
    std::vector<std::uint8_t> take() { return std::move(m_bytes); }

private:
    std::vector<std::uint8_t> m_bytes;
};

class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> bytes) : m_bytes(bytes) {}
    std::uint8_t u8() { return m_bytes[m_at++]; }
    std::uint32_t u32() {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= std::uint32_t{m_bytes[m_at++]} << (8 * i);
        return v;
    }
    std::uint64_t u64() {
        std::uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= std::uint64_t{m_bytes[m_at++]} << (8 * i);
        return v;
    }
    float f32() {
        const std::size_t at = m_at;
        return finite(std::bit_cast<float>(u32()), at);
    }
    double f64() {
        const std::size_t at = m_at;
        return finite(std::bit_cast<double>(u64()), at);
    }
    std::string text(std::size_t size) {
        const auto* begin = reinterpret_cast<const char*>(m_bytes.data() + m_at);
        const std::size_t length = std::find(begin, begin + size, '\0') - begin;
        if (length == size) throw Error("frame state: the status text has no terminator");
        m_at += size;
        return std::string(begin, length);
    }

private:
    template <typename T>
    static T finite(T v, std::size_t at) {
        if (!std::isfinite(v)) throw Error("frame state: a non-finite number at byte " + std::to_string(at));
        return v;
    }
    std::span<const std::uint8_t> m_bytes;
    std::size_t m_at = 0;
};

}  // namespace

std::uint32_t effectBits(const render::Effects& e) noexcept {
    const bool bits[] = {e.shadows, e.ssao, e.sky, e.fog, e.bloom, e.tonemap, e.fxaa, e.legend, e.textures, e.farField};
    std::uint32_t result = 0;
    for (std::size_t i = 0; i < std::size(bits); ++i) result |= bits[i] ? 1u << i : 0u;
    return result;
}

std::size_t frameStateBytes(std::size_t landmarks) noexcept { return kFixedBytes + kLandmarkBytes * landmarks; }

std::vector<std::uint8_t> encodeFrameState(const FrameState& state) {
    Writer out(frameStateBytes(state.landmarks.size()));
    out.u32(kMagic);
    out.u64(state.frame);
    out.f64(state.time_s);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out.f64(state.T_wall_city[c][r]);
    for (int i = 0; i < 3; ++i) out.f64(state.head.position_wall_m[i]);
    out.f64(state.head.R_wall_head.w);
    out.f64(state.head.R_wall_head.x);
    out.f64(state.head.R_wall_head.y);
    out.f64(state.head.R_wall_head.z);
    out.f64(state.ipd_m);
    out.f64(state.near_wall_m);
    out.u8(static_cast<std::uint8_t>(state.stereo));
    out.u8(state.stop ? 1 : 0);
    out.u32(state.loaFrom);
    out.u32(state.loaTo);
    out.f32(state.loaBlend);
    out.u32(state.effects);
    out.u32(static_cast<std::uint32_t>(state.pointedLandmark));
    out.u32(static_cast<std::uint32_t>(state.landmarks.size()));
    out.text(state.status, FrameState::kStatusBytes);
    out.u8(state.comfort ? 1 : 0);
    out.f64(state.comfortEyeSeparation_city_m);
    out.f64(state.comfortFocus_city_m);
    for (const LandmarkState& l : state.landmarks) {
        for (const float v : {l.offset_m[0], l.offset_m[1], l.scale, l.radius_m, l.clipCentre_m[0], l.clipCentre_m[1], l.distance_m})
            out.f32(v);
    }
    return out.take();
}

FrameState decodeFrameState(std::span<const std::uint8_t> bytes, std::size_t landmarks) {
    if (bytes.size() != frameStateBytes(0) && bytes.size() != frameStateBytes(landmarks))
        throw Error("frame state: " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(frameStateBytes(0)) + " or " +
                    std::to_string(frameStateBytes(landmarks)) + " (" + std::to_string(landmarks) + " dynamic landmarks)");
    Reader in(bytes);
    if (in.u32() != kMagic) throw Error("frame state: not a citywall frame state (bad magic)");
    FrameState state;
    state.frame = in.u64();
    state.time_s = in.f64();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) state.T_wall_city[c][r] = in.f64();
    for (int i = 0; i < 3; ++i) state.head.position_wall_m[i] = in.f64();
    state.head.R_wall_head.w = in.f64();
    state.head.R_wall_head.x = in.f64();
    state.head.R_wall_head.y = in.f64();
    state.head.R_wall_head.z = in.f64();
    state.ipd_m = in.f64();
    state.near_wall_m = in.f64();
    const std::uint8_t stereo = in.u8();
    if (stereo > static_cast<std::uint8_t>(render::StereoMode::QuadBuffer)) throw Error("frame state: unknown stereo mode " + std::to_string(stereo));
    state.stereo = static_cast<render::StereoMode>(stereo);
    const std::uint8_t stop = in.u8();
    if (stop > 1) throw Error("frame state: the stop flag is " + std::to_string(stop));
    state.stop = stop == 1;
    state.loaFrom = in.u32();
    state.loaTo = in.u32();
    state.loaBlend = in.f32();
    if (state.loaBlend < 0.0f || state.loaBlend > 1.0f) throw Error("frame state: LOA blend " + std::to_string(state.loaBlend) + " outside 0..1");
    state.effects = in.u32();
    state.pointedLandmark = static_cast<std::int32_t>(in.u32());
    const std::uint32_t count = in.u32();
    if (count != (bytes.size() - kFixedBytes) / kLandmarkBytes) throw Error("frame state: " + std::to_string(count) + " landmarks in a buffer for " +
                                                                            std::to_string((bytes.size() - kFixedBytes) / kLandmarkBytes));
    if (state.pointedLandmark < -1 || state.pointedLandmark >= static_cast<std::int32_t>(landmarks))
        throw Error("frame state: pointed landmark " + std::to_string(state.pointedLandmark) + " of " + std::to_string(landmarks));
    state.status = in.text(FrameState::kStatusBytes);
    const std::uint8_t comfort = in.u8();
    if (comfort > 1) throw Error("frame state: the comfort flag is " + std::to_string(comfort));
    state.comfort = comfort == 1;
    state.comfortEyeSeparation_city_m = in.f64();
    state.comfortFocus_city_m = in.f64();
    if (state.comfort && !(state.comfortFocus_city_m > 0.0 && state.comfortEyeSeparation_city_m >= 0.0))
        throw Error("frame state: comfort stereo with focus " + std::to_string(state.comfortFocus_city_m) + " m and eye separation " +
                    std::to_string(state.comfortEyeSeparation_city_m) + " m");
    state.landmarks.resize(count);
    for (LandmarkState& l : state.landmarks) {
        l.offset_m[0] = in.f32();
        l.offset_m[1] = in.f32();
        l.scale = in.f32();
        l.radius_m = in.f32();
        l.clipCentre_m[0] = in.f32();
        l.clipCentre_m[1] = in.f32();
        l.distance_m = in.f32();
    }
    return state;
}

bool operator==(const FrameState& a, const FrameState& b) { return encodeFrameState(a) == encodeFrameState(b); }

std::uint64_t frameStateHash(const FrameState& state) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const std::uint8_t byte : encodeFrameState(state)) hash = (hash ^ byte) * 1099511628211ull;
    return hash;
}

std::vector<render::LandmarkInstance> landmarkInstancesOf(const FrameState& state, std::span<const scene::SceneDynamicLandmark> table) {
    std::vector<render::LandmarkInstance> instances;
    instances.reserve(state.landmarks.size());
    for (std::size_t i = 0; i < state.landmarks.size() && i < table.size(); ++i) {
        const LandmarkState& l = state.landmarks[i];
        render::LandmarkInstance instance{};
        instance.offset_m[0] = l.offset_m[0];
        instance.offset_m[1] = l.offset_m[1];
        instance.scale = l.scale;
        instance.radius_m = l.radius_m;
        instance.clipCentre_m[0] = l.clipCentre_m[0];
        instance.clipCentre_m[1] = l.clipCentre_m[1];
        instance.featureId = table[i].featureId;
        instance.distance_m = l.distance_m;
        instances.push_back(instance);
    }
    return instances;
}

render::FrameView frameViewOf(const FrameState& state, const render::Screen& screen, std::size_t screenIndex,
                              std::span<const render::LandmarkInstance> instances, std::span<const std::string_view> labels) {
    render::FrameView view;
    view.T_wall_city = state.T_wall_city;
    if (state.comfort && state.stereo != render::StereoMode::Mono) {
        // The rig is in city metres (it follows the city, whatever the navigation's scale); the
        // projection is the room's.
        const double wallPerCity = render::uniformScale(state.T_wall_city);
        view.eyes = render::convergedStereoViews(screen, state.head, state.comfortEyeSeparation_city_m * wallPerCity,
                                                 state.comfortFocus_city_m * wallPerCity, state.stereo, state.near_wall_m,
                                                 state.near_wall_m * 1e6);
    } else {
        view.eyes = render::stereoViews(screen, state.head, state.ipd_m, state.stereo, state.near_wall_m, state.near_wall_m * 1e6);
    }
    view.loaFrom = state.loaFrom;
    view.loaTo = state.loaTo;
    view.loaBlend = state.loaBlend;
    if (screenIndex == 0 && state.pointedLandmark >= 0 && static_cast<std::size_t>(state.pointedLandmark) < labels.size())
        view.pointedLandmark = labels[static_cast<std::size_t>(state.pointedLandmark)];
    view.statusText = state.status;
    view.landmarks = instances;
    double maxScale = 1.0;
    for (const render::LandmarkInstance& landmark : instances) maxScale = std::max(maxScale, double(landmark.scale));
    view.legendMaxScale = maxScale;
    return view;
}

}  // namespace cw::app
