#pragma once
// What a call threw, for tests of functions that report failure as cw::Error: the message, so a
// test compares it exactly and fails when it regresses.

#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "cw/core/Error.h"

namespace cw::test {

/// The what() of the cw::Error that `body` throws; a test failure (and "") when it returns
/// normally. Anything other than cw::Error propagates, failing the test as an unexpected exception.
template <typename Body>
std::string thrownMessage(Body&& body) {
    try {
        std::forward<Body>(body)();
    } catch (const cw::Error& error) {
        return error.what();
    }
    ADD_FAILURE() << "expected a cw::Error, but the call returned normally";
    return {};
}

}  // namespace cw::test
