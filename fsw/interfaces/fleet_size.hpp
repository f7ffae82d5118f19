// The fleet's maximum: how many followers one scenario flies (sim [fleet].followers) and so how
// many spacecraft partitions a ground participant reads. One definition for fsw/config
// (fleet_table.hpp), the DDS topics (io/dds/topics.hpp) and the ground tools.
#pragma once

namespace fsw::interfaces {

inline constexpr int kMaxFollowers = 32;

}  // namespace fsw::interfaces
