#pragma once
// Shared by the C ABI's files: the error text of calls without an engine handle.
#include <string>

namespace nav::capi {
/// nav_last_error(NULL): the last failed call of this thread without an engine handle.
extern thread_local std::string t_create_error;
}  // namespace nav::capi
