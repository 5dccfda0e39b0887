#include "nav/core/stop_request.hpp"

#include <atomic>

namespace nav {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

}  // namespace

void requestStop() { g_stop.store(true, std::memory_order_relaxed); }

bool stopRequested() { return g_stop.load(std::memory_order_relaxed); }

}  // namespace nav
