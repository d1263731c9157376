// Mocked-tracker simulation: a scripted user (walking across a three-screen CAVE, leaning in,
// turning the head) is streamed as real DTrack2 datagrams over loopback UDP into the real DTrack
// driver and tracker thread, through WallTracking (the viewer's per-frame head and fault logic)
// and ViewSession into the real renderer, one render per screen. The rendered frames must show
// what head-tracked stereo promises:
//  - a point on a screen's physical plane lands on the same pixel from every head position;
//  - a point behind or in front of a screen appears where the line from the eye through it meets
//    the screen (parallax), in each eye (disparity: uncrossed behind, crossed in front);
//  - a dropout holds, then eases to the default head and says so in the overlay; recovery follows.

#include <chrono>
#include <cmath>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cw/core/Clock.h>
#include <cw/render/Renderer.h>
#include <cw/render/WallConfig.h>
#include <cw/tracking/DTrackWriter.h>

#include "GlTestContext.h"
#include "TestScenes.h"
#include "ViewSession.h"
#include "WallTracking.h"

namespace cw {
namespace {

using render::Eye;

constexpr int kScreenWidth_px = 384;   // per screen, both eyes side by side: 192 px per eye
constexpr int kScreenHeight_px = 192;


/// The CAVE of app/walls/cave.json with small viewports, a DTrack whose room frame is z up and
/// y toward the front screen (the usual DTrack room calibration), and no filtering, so that the
/// rendered head is exactly the streamed one (after `recover_s` of easing at first sight).
std::string caveJson(int port, double recover_s) {
    const int w = kScreenWidth_px, h = kScreenHeight_px;
    return R"({
      "window": {"size": [)" + std::to_string(3 * w) + ", " + std::to_string(h) + R"(]},
      "eye_separation_m": 0.064, "stereo": "side-by-side",
      "screens": [
        {"name": "left",  "pa": [-1.5, 0.0, 1.5],  "pb": [-1.5, 0.0, -1.5], "pc": [-1.5, 2.4, 1.5],  "viewport": [0, 0, )" +
           std::to_string(w) + ", " + std::to_string(h) + R"(]},
        {"name": "front", "pa": [-1.5, 0.0, -1.5], "pb": [1.5, 0.0, -1.5],  "pc": [-1.5, 2.4, -1.5], "viewport": [)" +
           std::to_string(w) + ", 0, " + std::to_string(w) + ", " + std::to_string(h) + R"(]},
        {"name": "right", "pa": [1.5, 0.0, -1.5],  "pb": [1.5, 0.0, 1.5],   "pc": [1.5, 2.4, -1.5],  "viewport": [)" +
           std::to_string(2 * w) + ", 0, " + std::to_string(w) + ", " + std::to_string(h) + R"(]}
      ],
      "default_head": {"position_m": [0.0, 1.7, 0.0]},
      "trackers": [{"spec": "dtrack:udp://127.0.0.1:)" + std::to_string(port) + R"(",
                    "rotation_wxyz": [0.7071067811865476, -0.7071067811865476, 0.0, 0.0]}],
      "head_target": "body0",
      "filtering": {"filter": false, "timeout_s": 0.15, "hold_s": 0.2, "ease_s": 0.3, "recover_s": )" +
           std::to_string(recover_s) + R"(}
    })";
}

/// One streamed DTrack datagram with the head at `head` (wall frame).
std::string headPacket(std::uint32_t frame, const render::HeadPose& head, const tracking::RigidTransform& T_wall_device) {
    const glm::dquat R_device_wall = glm::inverse(T_wall_device.rotation);
    tracking::DTrackPacketRecord packet;
    packet.frame = frame;
    packet.timestamp_s = frame / 60.0;
    packet.bodies.push_back({.id = 0,
                             .quality = 1.0,
                             .position_m = R_device_wall * (head.position_wall_m - T_wall_device.translation_m),
                             .R_room_body = glm::mat3_cast(R_device_wall * head.R_wall_head)});
    return tracking::formatDTrackPacket(packet);
}

/// A marker: a thin square facing the front screen, given in the wall frame.
struct Marker {
    glm::dvec3 centre_wall_m;
    double halfSize_m;
};

/// The axis-aligned city box of a wall-frame box (navigation here is a pure axis permutation).
void addWallBox(scene::SceneData& data, std::uint32_t id, const glm::dmat4& T_city_wall, const glm::dvec3& centre,
                const glm::dvec3& halfExtents) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec3 p = centre + halfExtents * glm::dvec3(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
        const glm::dvec3 c(T_city_wall * glm::dvec4(p, 1.0));
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    test::addBox(data, id, scene::SceneKind::Block, scene::loaBit(1), {float(lo.x), float(lo.y), float(lo.z)},
                 {float(hi.x), float(hi.y), float(hi.z)});
}

/// One LOA and four posts 3 km out: the scene's bounds (which size the ground plane) then stay
/// the same when a marker is added, so a render with a marker differs from one without only there.
scene::SceneData baseScene() {
    scene::SceneData data;
    data.loas.push_back({1, 1, 0, 0, 0, 0, 0, 0.0f});
    std::uint32_t id = 100;
    for (const float x : {-3000.0f, 3000.0f})
        for (const float y : {-3000.0f, 3000.0f}) test::addBox(data, id++, scene::SceneKind::Block, scene::loaBit(1), {x, y, 0.0f}, {x + 1, y + 1, 60.0f});
    return data;
}

/// Where `marker` shows in `eye`'s half of a side-by-side screen image: the centroid of the pixels
/// that differ from the marker-free render, in screen metres from pa (u along pb - pa, v along
/// pc - pa); std::nullopt when nothing differs there.
std::optional<glm::dvec2> markerOnScreen(const render::Image& with, const render::Image& without, Eye eye,
                                         const render::ScreenBasis& basis) {
    const int half = with.width / 2;
    const int x0 = eye == Eye::Left ? 0 : half;
    double sx = 0.0, sy = 0.0;
    int count = 0;
    for (int y = 0; y < with.height; ++y)
        for (int x = x0; x < x0 + half; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * with.width + x) * 3;
            int diff = 0;
            for (int c = 0; c < 3; ++c) diff += std::abs(int(with.pixels[i + c]) - int(without.pixels[i + c]));
            if (diff > 24) sx += x - x0 + 0.5, sy += y + 0.5, ++count;
        }
    if (count == 0) return std::nullopt;
    return glm::dvec2(sx / count / half * basis.width_m, (1.0 - sy / count / with.height) * basis.height_m);
}

/// Where the line from `eye` through `point` meets the screen plane, in screen metres from pa.
glm::dvec2 predictedOnScreen(const render::Screen& screen, const glm::dvec3& eye, const glm::dvec3& point) {
    const render::ScreenBasis b = render::screenBasis(screen);
    const double t = glm::dot(screen.pa_m - eye, b.normal) / glm::dot(point - eye, b.normal);
    const glm::dvec3 hit = eye + t * (point - eye);
    return {glm::dot(hit - screen.pa_m, b.right), glm::dot(hit - screen.pa_m, b.up)};
}

class TrackedWallSimulation : public ::testing::Test {
protected:
    /// Recovery easing: none where the test compares rendered heads with streamed ones.
    virtual double recover_s() const { return 0.0; }

    void SetUp() override {
        CW_REQUIRE_GL();
        port = tracking::freeLoopbackUdpPort();
        ASSERT_GT(port, 0);
        wall = render::parseWallConfig(caveJson(port, recover_s()), "simulated cave");
        T_wall_device = {wall.trackers[0].rotation, wall.trackers[0].translation_m};
        base = baseScene();
        baseFile.emplace(test::sceneFileOf(base));
        app::ViewSettings settings;
        settings.stereo = wall.stereo;
        settings.ipd_m = wall.eyeSeparation_m;
        settings.fixedLoa = 1;
        session.emplace(*baseFile, settings, [](double, double) { return 0.0; });
        std::vector<render::Screen> screens;
        for (const auto& s : wall.screens) screens.push_back(s.screen);
        session->setWall(screens, wall.defaultHead);
        session->jumpTo({.position_city_m = {0.0, 0.0, 50.0}, .yaw_rad = 0.0, .pitch_rad = 0.0});
        T_city_wall = glm::inverse(session->frameView(0).T_wall_city);

        render::RendererSettings rendererSettings;
        rendererSettings.stereo = wall.stereo;
        rendererSettings.width_px = kScreenWidth_px;
        rendererSettings.height_px = kScreenHeight_px;
        rendererSettings.effects = render::parseEffects("none");
        plain = render::Renderer::create(*baseFile, rendererSettings);
        tracking.emplace(wall, std::span<const std::string>{}, std::nullopt, clock);
        sender.emplace(port);
        this->rendererSettings = rendererSettings;
    }

    /// The renderer of the base scene plus `markers` (ids from 1).
    std::unique_ptr<render::Renderer> rendererWith(const std::vector<std::pair<glm::dvec3, glm::dvec3>>& boxes) {
        scene::SceneData data = base;
        std::uint32_t id = 1;
        for (const auto& [centre, half] : boxes) addWallBox(data, id++, T_city_wall, centre, half);
        markedScene.emplace(test::sceneFileOf(data));
        return render::Renderer::create(*markedScene, rendererSettings);
    }

    /// Streams `head` as DTrack frame `frame`, one 60 Hz frame period after the last one on the
    /// simulated clock, and waits until the tracker has it. The real-time deadline only bounds a
    /// failing test: the outcome never depends on how long the datagram took.
    void stream(std::uint32_t frame, const render::HeadPose& head) {
        clock.advance(1.0 / 60.0);
        ASSERT_TRUE(sender->send(headPacket(frame, head, T_wall_device)));
        const auto start = std::chrono::steady_clock::now();
        const tracking::Tracker& tracker = *tracking->trackers()[0];
        const auto arrived = [&] {
            const auto sample = tracking->latest("body0");
            return sample && sample->frame == frame;
        };
        while (!tracker.waitUntil(arrived, std::chrono::milliseconds(50))) {
            const auto now = std::chrono::steady_clock::now();
            ASSERT_LT(now - start, std::chrono::seconds(60)) << "frame " << frame << " never reached the tracker";
            // Nothing yet after 50 ms: the first datagrams may beat the tracker thread's bind().
            if (!tracking->latest("body0")) {
                ASSERT_TRUE(sender->send(headPacket(frame, head, T_wall_device)));
            }
        }
    }

    /// The head the viewer would use now, applied to the session.
    app::TrackedFrame applyTracking() {
        const app::TrackedFrame frame = tracking->update();
        session->setHead(frame.head);
        session->advance({}, 0.0);
        return frame;
    }

    render::Image renderScreen(render::Renderer& renderer, std::size_t screen, std::string_view status = {}) {
        render::FrameView view = session->frameView(screen);
        view.statusText = status;
        renderer.render(view);
        return renderer.readComposed();
    }

    int port = 0;
    render::WallConfig wall;
    tracking::RigidTransform T_wall_device;
    scene::SceneData base;
    std::optional<scene::SceneFile> baseFile, markedScene;
    std::optional<app::ViewSession> session;
    glm::dmat4 T_city_wall{1.0};
    render::RendererSettings rendererSettings;
    std::unique_ptr<render::Renderer> plain;
    ManualClock clock;  // samples and the head's hold/ease run on it; before `tracking`, which uses it
    std::optional<app::WallTracking> tracking;
    std::optional<tracking::UdpSender> sender;
};

/// The scripted user: walking across the CAVE, leaning in toward the front screen, turning the head.
std::vector<render::HeadPose> scriptedHeadPath() {
    std::vector<render::HeadPose> path;
    for (double x : {-0.6, -0.2, 0.3, 0.7}) path.push_back({{x, 1.7, 0.2}, {1.0, 0.0, 0.0, 0.0}});
    for (double z : {-0.3, -0.6}) path.push_back({{0.1, 1.6, z}, {1.0, 0.0, 0.0, 0.0}});
    for (double yaw_deg : {35.0, -40.0})
        path.push_back({{0.0, 1.75, 0.0}, glm::angleAxis(glm::radians(yaw_deg), glm::dvec3(0.0, 1.0, 0.0))});
    path.push_back({{0.2, 1.7, 0.1}, glm::angleAxis(glm::radians(15.0), glm::dvec3(1.0, 0.0, 0.0))});  // looking up
    return path;
}

TEST_F(TrackedWallSimulation, ScreenPlanePointsStayPutAndDepthFollowsTheParallaxGeometry) {
    const render::Screen& front = wall.screens[1].screen;
    const render::Screen& left = wall.screens[0].screen;
    const render::ScreenBasis frontBasis = render::screenBasis(front);
    const render::ScreenBasis leftBasis = render::screenBasis(left);
    // On the front plane, 1 m behind it, 0.6 m in front of it, and on the left screen's plane.
    const Marker onFront{{0.4, 1.3, -1.5}, 0.06};
    const Marker behind{{-0.4, 1.5, -2.5}, 0.1};
    const Marker inFront{{0.2, 1.2, -1.1}, 0.04};
    const Marker onLeft{{-1.5, 1.2, 0.3}, 0.06};
    auto frontMarker = rendererWith({{onFront.centre_wall_m, {onFront.halfSize_m, onFront.halfSize_m, 0.005}}});
    auto behindMarker = rendererWith({{behind.centre_wall_m, {behind.halfSize_m, behind.halfSize_m, 0.005}}});
    auto inFrontMarker = rendererWith({{inFront.centre_wall_m, {inFront.halfSize_m, inFront.halfSize_m, 0.005}}});
    auto leftMarker = rendererWith({{onLeft.centre_wall_m, {0.005, onLeft.halfSize_m, onLeft.halfSize_m}}});
    ASSERT_TRUE(frontMarker && behindMarker && inFrontMarker && leftMarker);

    const double pxPerMetre = (kScreenWidth_px / 2) / frontBasis.width_m;  // 64 px per metre, each eye
    std::uint32_t frame = 0;
    std::optional<glm::dvec2> firstFront, firstLeft;
    double worstPlane_px = 0.0, worstParallax_px = 0.0, worstDisparity_px = 0.0;
    for (const render::HeadPose& head : scriptedHeadPath()) {
        stream(++frame, head);
        const app::TrackedFrame tracked = applyTracking();
        ASSERT_EQ(tracked.headState, tracking::TargetState::Live);
        ASSERT_NEAR(glm::distance(tracked.head.position_wall_m, head.position_wall_m), 0.0, 1e-5) << "frame " << frame;

        const render::Image frontPlain = renderScreen(*plain, 1);
        const render::Image leftPlain = renderScreen(*plain, 0);
        const render::Image frontImage = renderScreen(*frontMarker, 1);
        const render::Image leftImage = renderScreen(*leftMarker, 0);
        const render::Image behindImage = renderScreen(*behindMarker, 1);
        const render::Image inFrontImage = renderScreen(*inFrontMarker, 1);
        std::map<Eye, glm::dvec2> behindSeen, inFrontSeen;
        for (const Eye eye : {Eye::Left, Eye::Right}) {
            const glm::dvec3 eyeAt = render::eyePosition(tracked.head, eye, wall.eyeSeparation_m);
            // On the screen plane: the same place for every head and both eyes.
            const auto onPlane = markerOnScreen(frontImage, frontPlain, eye, frontBasis);
            ASSERT_TRUE(onPlane) << "frame " << frame;
            if (!firstFront) firstFront = onPlane;
            worstPlane_px = std::max(worstPlane_px, glm::distance(*onPlane, *firstFront) * pxPerMetre);
            const auto onSide = markerOnScreen(leftImage, leftPlain, eye, leftBasis);
            ASSERT_TRUE(onSide) << "frame " << frame;
            if (!firstLeft) firstLeft = onSide;
            worstPlane_px = std::max(worstPlane_px, glm::distance(*onSide, *firstLeft) * pxPerMetre);
            // Off the plane: where the eye's line through the point meets the screen.
            const auto far = markerOnScreen(behindImage, frontPlain, eye, frontBasis);
            const auto near = markerOnScreen(inFrontImage, frontPlain, eye, frontBasis);
            ASSERT_TRUE(far && near) << "frame " << frame;
            worstParallax_px = std::max(
                {worstParallax_px,
                 glm::distance(*far, predictedOnScreen(front, eyeAt, behind.centre_wall_m)) * pxPerMetre,
                 glm::distance(*near, predictedOnScreen(front, eyeAt, inFront.centre_wall_m)) * pxPerMetre});
            behindSeen[eye] = *far;
            inFrontSeen[eye] = *near;
        }
        // Disparity along the eyes' baseline: uncrossed (right eye's image to the right) behind the
        // screen, crossed in front, by the size the geometry gives.
        const glm::dvec3 baseline = render::eyePosition(tracked.head, Eye::Right, wall.eyeSeparation_m) -
                                    render::eyePosition(tracked.head, Eye::Left, wall.eyeSeparation_m);
        const glm::dvec2 baselineOnScreen = glm::normalize(
            glm::dvec2(glm::dot(baseline, frontBasis.right), glm::dot(baseline, frontBasis.up)));
        const auto predictedDisparity = [&](const glm::dvec3& point) {
            return glm::dot(predictedOnScreen(front, render::eyePosition(tracked.head, Eye::Right, wall.eyeSeparation_m), point) -
                                predictedOnScreen(front, render::eyePosition(tracked.head, Eye::Left, wall.eyeSeparation_m), point),
                            baselineOnScreen);
        };
        const double behindDisparity = glm::dot(behindSeen[Eye::Right] - behindSeen[Eye::Left], baselineOnScreen);
        const double inFrontDisparity = glm::dot(inFrontSeen[Eye::Right] - inFrontSeen[Eye::Left], baselineOnScreen);
        EXPECT_GT(behindDisparity, 0.0) << "uncrossed behind the screen, frame " << frame;
        EXPECT_LT(inFrontDisparity, 0.0) << "crossed in front of the screen, frame " << frame;
        worstDisparity_px = std::max({worstDisparity_px,
                                      std::abs(behindDisparity - predictedDisparity(behind.centre_wall_m)) * pxPerMetre,
                                      std::abs(inFrontDisparity - predictedDisparity(inFront.centre_wall_m)) * pxPerMetre});
    }
    std::printf("[          ] %u head poses over DTrack/UDP: screen-plane points moved at most %.2f px; parallax off "
                "by at most %.2f px; disparity off by at most %.2f px\n",
                frame, worstPlane_px, worstParallax_px, worstDisparity_px);
    EXPECT_LT(worstPlane_px, 1.0);
    EXPECT_LT(worstParallax_px, 1.0);
    EXPECT_LT(worstDisparity_px, 1.0);
    const tracking::TrackerStats stats = tracking->trackers()[0]->stats();
    EXPECT_EQ(stats.malformed + stats.truncated, 0u);
}

class TrackedWallDropout : public TrackedWallSimulation {
protected:
    double recover_s() const override { return 0.1; }
};

TEST_F(TrackedWallDropout, HoldsEasesToTheDefaultHeadAndRecovers) {
    const render::HeadPose leaning{{0.6, 1.5, -0.7}, {1.0, 0.0, 0.0, 0.0}};
    stream(1, leaning);
    EXPECT_EQ(applyTracking().headState, tracking::TargetState::Live);
    clock.advance(0.105);  // past the first-sight easing (0.1 s), the next frame within the 0.15 s timeout
    stream(2, leaning);
    applyTracking();

    // Garbage, a truncated datagram and an old frame between good ones are counted and change nothing.
    ASSERT_TRUE(sender->send(std::string("\x01\xff garbage \x7f", 13)));
    ASSERT_TRUE(sender->send(headPacket(3, leaning, T_wall_device).substr(0, 40)));  // cut inside the 6d block
    ASSERT_TRUE(sender->send(headPacket(1, {{-1.0, 1.0, 1.0}, {1.0, 0.0, 0.0, 0.0}}, T_wall_device)));
    stream(4, leaning);
    const tracking::TrackerStats stats = tracking->trackers()[0]->stats();
    EXPECT_EQ(stats.malformed, 1u);
    EXPECT_EQ(stats.truncated, 1u);
    EXPECT_EQ(stats.reordered, 1u);
    EXPECT_NEAR(glm::distance(applyTracking().head.position_wall_m, leaning.position_wall_m), 0.0, 1e-5);

    // The stream stops: hold (0.15 s timeout, 0.2 s hold), ease (0.3 s), then the default head.
    std::vector<tracking::TargetState> seen;
    app::TrackedFrame last;
    for (int step = 0; step < 200; ++step) {  // 1 s of frames, 5 ms apart
        last = applyTracking();
        if (seen.empty() || seen.back() != last.headState) seen.push_back(last.headState);
        clock.advance(0.005);
    }
    EXPECT_EQ(seen, (std::vector<tracking::TargetState>{tracking::TargetState::Live, tracking::TargetState::Holding,
                                                        tracking::TargetState::Easing, tracking::TargetState::Default}));
    EXPECT_NEAR(glm::distance(last.head.position_wall_m, wall.defaultHead.position_wall_m), 0.0, 1e-9);
    EXPECT_NE(last.status.find("Head tracking lost"), std::string::npos) << last.status;

    // The overlay says so: the upper-left corner of the frame differs from a frame without status.
    const render::Image quiet = renderScreen(*plain, 1);
    const render::Image told = renderScreen(*plain, 1, last.status);
    int changedTopLeft = 0, changedElsewhere = 0;
    for (int y = 0; y < told.height; ++y)
        for (int x = 0; x < told.width / 2; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * told.width + x) * 3;
            if (told.pixels[i] != quiet.pixels[i] || told.pixels[i + 1] != quiet.pixels[i + 1]) {
                (y < told.height / 3 ? changedTopLeft : changedElsewhere)++;
            }
        }
    EXPECT_GT(changedTopLeft, 50);
    EXPECT_EQ(changedElsewhere, 0);

    // Samples again: live at once, eased back onto the tracked head rather than jumping.
    stream(10, leaning);
    const app::TrackedFrame back = applyTracking();
    EXPECT_EQ(back.headState, tracking::TargetState::Live);
    EXPECT_TRUE(back.status.empty());
    const double fromLive = glm::distance(back.head.position_wall_m, leaning.position_wall_m);
    EXPECT_GT(fromLive, 1e-3) << "eased back, not jumped";
    EXPECT_LE(fromLive, glm::distance(wall.defaultHead.position_wall_m, leaning.position_wall_m) + 1e-9)
        << "it starts from the default head";
    clock.advance(0.12);
    stream(11, leaning);
    EXPECT_NEAR(glm::distance(applyTracking().head.position_wall_m, leaning.position_wall_m), 0.0, 1e-5);
}

}  // namespace
}  // namespace cw
