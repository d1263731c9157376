#include <cw/core/Contract.h>

#include <gtest/gtest.h>

namespace cw {
namespace {

int checkedIndex(int index, int size) {
    CW_ASSERT(index >= 0 && index < size, "cw::checkedIndex(): index out of range");
    return index;
}

TEST(ContractDeathTest, AViolatedAssertAbortsWithItsMessageAndPlace) {
    EXPECT_EQ(checkedIndex(2, 3), 2);
    EXPECT_DEATH(checkedIndex(3, 3), "ContractTest.cpp:[0-9]+: contract violated: cw::checkedIndex\\(\\): index out of range");
}

TEST(ContractDeathTest, ExpectNamesTheCondition) {
    const int slots = 0;
    EXPECT_DEATH(CW_EXPECT(slots > 0), "contract violated: slots > 0");
}

TEST(Contract, StaysOnInReleaseBuilds) {
#ifdef NDEBUG
    EXPECT_DEATH(CW_ASSERT(false, "on in release"), "on in release");
#else
    GTEST_SKIP() << "a debug build: CW_ASSERT is on anyway";
#endif
}

}  // namespace
}  // namespace cw
