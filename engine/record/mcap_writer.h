// A minimal MCAP writer (https://mcap.dev/spec, format version 0): schemas, channels and messages,
// unchunked and uncompressed, followed by a summary section (every schema and channel again, the
// statistics, one summary offset per group) so that readers list topics and counts without a scan.
// Without chunk indexes, readers (mcap's Python and C++ readers, Foxglove, ros2 bag) read the messages
// linearly. Offline use only: it allocates and writes a file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hapticd::record {

class McapWriter {
 public:
  // Creates the file and writes the magic and the header record; throws RuntimeFailure naming the path.
  McapWriter(const std::filesystem::path& path, std::string_view profile, std::string_view library);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1 (0 is "no schema" in the spec).
  uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  uint16_t add_channel(uint16_t schema_id, std::string_view topic, std::string_view message_encoding);
  // log_time_ns and publish_time_ns: ns since the epoch; the data is the encoded message as is.
  void write_message(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                     const std::vector<uint8_t>& data);
  // Data end, summary, footer, closing magic; throws RuntimeFailure on an I/O error.
  void close();

  uint64_t message_count() const { return message_count_; }
  std::vector<uint64_t> channel_message_counts() const;  // by channel, in the order they were added

 private:
  struct Schema {
    uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    uint16_t id, schema_id;
    std::string topic, encoding;
    uint64_t messages = 0;
  };
  void write_record(uint8_t opcode, const std::vector<uint8_t>& body);
  static std::vector<uint8_t> schema_body(const Schema& s);
  static std::vector<uint8_t> channel_body(const Channel& c);

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;  // bytes written so far
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  uint64_t message_count_ = 0;
  uint64_t first_ns_ = 0, last_ns_ = 0;
  std::vector<uint8_t> scratch_;
};

}  // namespace hapticd::record
