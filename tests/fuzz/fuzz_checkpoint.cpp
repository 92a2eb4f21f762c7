// libFuzzer target: a checkpoint file. Each input is read twice: as it is (the
// checksum turns away nearly every mutation), and with the checksum recomputed,
// as a file forged to pass it would be, so that the mutations reach the sections'
// readers and the stored scene.
#include <cstring>
#include <string>

#include "fuzz_common.hpp"
#include "granular/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  granular::fuzz::expect_result_or_error([&] { granular::parse_checkpoint(bytes, "fuzz.ckpt"); });
  constexpr std::size_t kHeader = 24;  // magic, version, section count, payload length
  if (bytes.size() >= kHeader + 8) {
    const std::uint64_t sum = granular::checkpoint_checksum(bytes.data() + kHeader, bytes.size() - kHeader - 8);
    for (int k = 0; k < 8; ++k) bytes[bytes.size() - 8 + k] = static_cast<char>((sum >> (8 * k)) & 0xff);
    granular::fuzz::expect_result_or_error([&] { granular::parse_checkpoint(bytes, "fuzz.ckpt"); });
  }
  return 0;
}
