// A warm renderer allocates nothing per frame (issue 18): every frame of a moving camera with
// every effect, an enlarged landmark, the legend and a status line, in each stereo mode. The
// global operator new of this executable (and only of it: it is a test binary of its own) counts
// the allocations made on the counting thread while counting is on; the GL driver's own C
// allocations are not ours and are not counted.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <span>

#include <gtest/gtest.h>

#include <cw/render/Renderer.h>
#include <cw/render/StereoViews.h>

#include "GlTestContext.h"
#include "RendererTestViews.h"
#include "TestScenes.h"

namespace {

thread_local bool tCounting = false;
thread_local std::size_t tAllocations = 0;

}  // namespace

// Every replaceable form, so that whatever a library news (LLVM in llvmpipe takes the nothrow
// one) is freed by the matching delete: all of them are malloc and free here. GCC, seeing a delete
// inlined into the free it is, warns of a mismatch it cannot see is none.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* countedAllocation(std::size_t size, std::size_t alignment = 0) noexcept {
    if (tCounting) ++tAllocations;
    if (size == 0) size = 1;
    if (alignment <= alignof(std::max_align_t)) return std::malloc(size);
    return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
}

void* operator new(std::size_t size) {
    if (void* memory = countedAllocation(size)) return memory;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return countedAllocation(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return countedAllocation(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
    if (void* memory = countedAllocation(size, static_cast<std::size_t>(alignment))) return memory;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) { return ::operator new(size, alignment); }
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
    return countedAllocation(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
    return countedAllocation(size, static_cast<std::size_t>(alignment));
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete(void* memory, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete[](void* memory, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete(void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::align_val_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t, std::align_val_t) noexcept { std::free(memory); }
void operator delete(void* memory, std::align_val_t, const std::nothrow_t&) noexcept { std::free(memory); }
void operator delete[](void* memory, std::align_val_t, const std::nothrow_t&) noexcept { std::free(memory); }

namespace {

using namespace cw::render;

/// Allocations made by `frame` on this thread.
template <typename Frame>
std::size_t allocationsOf(Frame&& frame) {
    tAllocations = 0;
    tCounting = true;
    frame();
    tCounting = false;
    return tAllocations;
}

TEST(RendererAllocation, AWarmRendererAllocatesNothingPerFrame) {
    CW_REQUIRE_GL();
    cw::scene::SceneData data;
    data.crs = "local";
    data.loas.push_back({1, 1, 0, 0, 0, 0, 0, 0.0f});
    cw::test::addBox(data, 1, cw::scene::SceneKind::Block, cw::scene::loaBit(1), {-10.0f, 40.0f, 0.0f}, {10.0f, 60.0f, 20.0f});
    cw::test::addBox(data, 3, cw::scene::SceneKind::Landmark, cw::scene::loaBit(1), {30.0f, 60.0f, 0.0f}, {36.0f, 66.0f, 50.0f},
                     cw::scene::kVertexLandmark | cw::scene::kVertexDynamicLandmark);
    data.dynamicLandmarks.push_back({3, {33.0f, 63.0f, 0.0f}, 50.0f, 4.2f, 100.0f, 400.0f, 1, 0u, {}});
    const cw::scene::SceneFile scene = cw::test::sceneFileOf(data);
    const LandmarkInstance enlarged{{0.0f, 0.0f}, 1.5f, 6.3f, {33.0f, 63.0f}, 3u, 200.0f};
    for (const StereoMode mode : {StereoMode::Mono, StereoMode::SideBySide, StereoMode::Anaglyph, StereoMode::QuadBuffer}) {
        SCOPED_TRACE(std::string(toString(mode)));
        auto renderer = cw::test::makeRenderer(scene, mode, parseEffects("all"));
        FrameView view = cw::test::frameOf(mode, cw::test::lookingNorth({0.0, -20.0, 12.0}));
        view.landmarks = std::span(&enlarged, 1);
        view.legendMaxScale = 1.5;
        view.pointedLandmark = "Fernsehturm, a landmark with a label longer than a short string";
        view.statusText = "Head tracking lost (1.2 s): holding the last pose";
        // The camera moves, so culling, sorting and the shadow cascades change every frame.
        const auto moveTo = [&](int frame) {
            view.T_wall_city = cw::test::lookingNorth({0.5 * frame, -20.0 - frame, 12.0 + 0.25 * frame});
        };
        // Warm: the first frames size the scratch lists, make every set of shadow maps (one per
        // screen of a wall, four), rasterise the texts.
        for (int frame = 0; frame < 6; ++frame) {
            moveTo(frame);
            renderer->render(view);
        }
        for (int frame = 6; frame < 11; ++frame) {
            moveTo(frame);
            EXPECT_EQ(allocationsOf([&] { renderer->render(view); }), 0u) << "frame " << frame;
        }
    }
}

}  // namespace
