#pragma once
// The layout keys of a CAN signal in a YAML file, read and checked in one place for every file
// that describes signals: the mapped drives (tablenav-drives/1) and the sensor frames
// (tablenav-sensors/1). For configuration loaders at start-up (allocates, throws).

#include <string>
#include <vector>

#include "nav/can/drive_config.hpp"
#include "nav/yamlio/reader.hpp"

namespace nav::can {

/// Reads offset_bits, type, bits, endian and scale from `entries` (the signal's mapping) into `s`,
/// whose id, extended and dlc are already set, and checks the result: float32 signals have 32
/// bits, big-endian and float32 ones are byte-aligned, the bits fit in the dlc, the scale is not
/// 0. Errors (nav::Error, FILE:LINE:COL) point at `at` (the signal's node) or the key.
void read_signal_layout(const yamlio::Reader& r, const YAML::Node& at,
                        const std::vector<yamlio::Reader::Entry>& entries, const std::string& what,
                        SignalSpec& s);

}  // namespace nav::can
