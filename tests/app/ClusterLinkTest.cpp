// ClusterLink over real MPI: ctest runs this binary under `mpirun --oversubscribe -np 3`, every
// rank running every test. Its own main() owns MPI (each test's link is a communicator of its
// own, so a failed test leaves nothing pending on the next one's). Faults are made the way they
// happen: a rank that does not come to the frame lock, a rank whose state hashes differently, a
// rank with another scene.

#include "ClusterLink.h"

#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <functional>

#include <gtest/gtest.h>

#include "FrameState.h"

namespace cw::app {
namespace {

std::string errorOf(const std::function<void()>& body) {
    try {
        body();
    } catch (const ClusterError& error) {
        return error.what();
    }
    return "";
}

TEST(ClusterLink, RanksAreThoseMpirunStarted) {
    ClusterLink link;
    EXPECT_EQ(link.size(), 3);
    EXPECT_EQ(link.root(), link.rank() == 0);
}

TEST(ClusterLink, EveryRankGetsRankZerosStateAndTheFramesLock) {
    ClusterLink link;
    for (std::uint64_t frame = 0; frame < 130; ++frame) {
        FrameState state;
        state.frame = frame;
        state.time_s = frame / 30.0;
        state.status = "frame " + std::to_string(frame);
        std::vector<std::uint8_t> mine = link.root() ? encodeFrameState(state) : std::vector<std::uint8_t>{};
        const FrameState received = decodeFrameState(link.shareState(frame, std::move(mine), frameStateBytes(0)), 0);
        ASSERT_EQ(received, state) << "rank " << link.rank() << " frame " << frame;
        link.frameLock(frame, frameStateHash(received));  // frames 0, 60 and 120 compare the hashes
    }
    EXPECT_FALSE(link.failed());
}

TEST(ClusterLink, AStateThatHashesDifferentlyStopsEveryRankAtItsFrame) {
    ClusterLink link;
    std::string message;
    for (std::uint64_t frame = 0; frame <= 60 && message.empty(); ++frame) {
        // Rank 2 drew frame 60 from something else (the hash is only compared every 60 frames).
        const std::uint64_t hash = link.rank() == 2 && frame == 60 ? 0xbad : 0x600d;
        message = errorOf([&] { link.frameLock(frame, hash); });
    }
    EXPECT_EQ(message, "cluster: frame 60: rank 2 drew from another state than rank 0 (hash 0x0000000000000bad against "
                       "0x000000000000600d); stopping");
    EXPECT_TRUE(link.failed());
}

TEST(ClusterLink, ARankThatDoesNotComeToTheFrameLockIsNamed) {
    ClusterLink link(std::chrono::milliseconds(2000));
    std::string message;
    for (std::uint64_t frame = 0; frame < 5 && message.empty(); ++frame) {
        if (link.rank() == 1 && frame == 3) {
            // Hung at frame 3: it comes back only once the others have given up on it (a barrier
            // on another communicator, which they enter after their frame lock failed).
            MPI_Barrier(MPI_COMM_WORLD);
            return;
        }
        message = errorOf([&] { link.frameLock(frame, 0); });
    }
    EXPECT_EQ(message, "cluster: rank 1 did not finish frame 3 within 2.0 s (a lost node or a hung driver); stopping");
    MPI_Barrier(MPI_COMM_WORLD);
}

TEST(ClusterLink, RanksOutOfStepAreNamed) {
    ClusterLink link;
    // Rank 2 skipped a frame.
    const std::uint64_t frame = link.rank() == 2 ? 8 : 7;
    EXPECT_EQ(errorOf([&] { link.frameLock(frame, 0); }),
              "cluster: rank 2 finished frame 8 while rank 0 finished frame 7 (their frames diverged); stopping");
}

TEST(ClusterLink, RanksThatDisagreeStopAtStartSayingWhat) {
    ClusterLink link;
    ClusterFingerprint mine{0x1234, 7, 9, "0.1.0", "city.cwscene"};
    if (link.rank() == 2) {
        mine.sceneChecksum = 0x5678;
        mine.scene = "other.cwscene";
    }
    EXPECT_EQ(errorOf([&] { link.agree(mine); }),
              "cluster: rank 2 differs from rank 0 in the scene file (other.cwscene, checksum 0x0000000000005678, against city.cwscene, "
              "0x0000000000001234)");
    ClusterLink again;
    EXPECT_EQ(errorOf([&] { again.agree({0x1234, 7, 9, "0.1.0", "city.cwscene"}); }), "");
}

}  // namespace
}  // namespace cw::app

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    const int failed = RUN_ALL_TESTS();
    int anyFailed = 0;
    MPI_Allreduce(&failed, &anyFailed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return anyFailed;
}
