// Boost.Asio for the drivers and emulators. Boost 1.74's awaitable.hpp uses std::exchange
// without including <utility>, which GCC 12 no longer pulls in by itself.
#pragma once

#include <utility>

#include <boost/asio.hpp>
