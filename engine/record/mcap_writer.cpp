#include "engine/record/mcap_writer.h"

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "engine/core/error.h"

namespace hapticd::record {

static_assert(std::endian::native == std::endian::little, "MCAP is little-endian; add byte swapping here");

namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// resize + memcpy: GCC 12 at -O3 misreads vector::insert of a byte range as an overflow (-Werror)
void append(std::vector<uint8_t>& b, const void* p, size_t n) {
  if (n == 0) return;
  const size_t at = b.size();
  b.resize(at + n);
  std::memcpy(b.data() + at, p, n);
}
template <typename T>
void put(std::vector<uint8_t>& b, T v) {
  append(b, &v, sizeof(T));
}
void put_string(std::vector<uint8_t>& b, std::string_view s) {  // uint32 length, then the bytes
  put<uint32_t>(b, static_cast<uint32_t>(s.size()));
  append(b, s.data(), s.size());
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, std::string_view profile, std::string_view library)
    : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw RuntimeFailure("cannot write " + path.string() + ": " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  if (std::fwrite(kMagic, 1, sizeof kMagic, file_) != sizeof kMagic)
    throw RuntimeFailure("cannot write " + path.string() + ": " + std::strerror(errno));
  offset_ = sizeof kMagic;
  std::vector<uint8_t> body;
  put_string(body, profile);
  put_string(body, library);
  write_record(kHeader, body);
}

McapWriter::~McapWriter() {
  if (file_ != nullptr) std::fclose(file_);  // close() not called: an error is being thrown
}

void McapWriter::write_record(uint8_t opcode, const std::vector<uint8_t>& body) {
  uint8_t prefix[9];
  prefix[0] = opcode;
  const uint64_t n = body.size();
  std::memcpy(prefix + 1, &n, sizeof n);
  if (std::fwrite(prefix, 1, sizeof prefix, file_) != sizeof prefix ||
      std::fwrite(body.data(), 1, body.size(), file_) != body.size())
    throw RuntimeFailure("cannot write " + path_.string() + ": " + std::strerror(errno));
  offset_ += sizeof prefix + body.size();
}

std::vector<uint8_t> McapWriter::schema_body(const Schema& s) {
  std::vector<uint8_t> b;
  put<uint16_t>(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_string(b, s.data);  // bytes: uint32 length, then the bytes
  return b;
}

std::vector<uint8_t> McapWriter::channel_body(const Channel& c) {
  std::vector<uint8_t> b;
  put<uint16_t>(b, c.id);
  put<uint16_t>(b, c.schema_id);
  put_string(b, c.topic);
  put_string(b, c.encoding);
  put<uint32_t>(b, 0);  // metadata: an empty map (its byte length)
  return b;
}

uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  const Schema s{static_cast<uint16_t>(schemas_.size() + 1), std::string(name), std::string(encoding),
                 std::string(data)};
  write_record(kSchema, schema_body(s));
  schemas_.push_back(s);
  return s.id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, std::string_view topic, std::string_view message_encoding) {
  const Channel c{static_cast<uint16_t>(channels_.size() + 1), schema_id, std::string(topic),
                  std::string(message_encoding)};
  write_record(kChannel, channel_body(c));
  channels_.push_back(c);
  return c.id;
}

void McapWriter::write_message(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                               const std::vector<uint8_t>& data) {
  Channel& c = channels_.at(static_cast<size_t>(channel_id - 1));
  scratch_.clear();
  put<uint16_t>(scratch_, channel_id);
  put<uint32_t>(scratch_, static_cast<uint32_t>(c.messages));  // sequence: per channel, from 0
  put<uint64_t>(scratch_, log_time_ns);
  put<uint64_t>(scratch_, publish_time_ns);
  append(scratch_, data.data(), data.size());  // the rest of the record, no length prefix
  write_record(kMessage, scratch_);
  if (message_count_ == 0 || log_time_ns < first_ns_) first_ns_ = log_time_ns;
  if (log_time_ns > last_ns_) last_ns_ = log_time_ns;
  ++c.messages;
  ++message_count_;
}

std::vector<uint64_t> McapWriter::channel_message_counts() const {
  std::vector<uint64_t> n;
  for (const Channel& c : channels_) n.push_back(c.messages);
  return n;
}

void McapWriter::close() {
  write_record(kDataEnd, std::vector<uint8_t>(4, 0));  // data section CRC 0: not computed
  // summary: every schema and channel again, then the statistics, then where each group starts
  const uint64_t summary_start = offset_;
  struct Group {
    uint8_t opcode;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  uint64_t start = offset_;
  for (const Schema& s : schemas_) write_record(kSchema, schema_body(s));
  if (!schemas_.empty()) groups.push_back({kSchema, start, offset_ - start});
  start = offset_;
  for (const Channel& c : channels_) write_record(kChannel, channel_body(c));
  if (!channels_.empty()) groups.push_back({kChannel, start, offset_ - start});
  start = offset_;
  std::vector<uint8_t> st;
  put<uint64_t>(st, message_count_);
  put<uint16_t>(st, static_cast<uint16_t>(schemas_.size()));
  put<uint32_t>(st, static_cast<uint32_t>(channels_.size()));
  put<uint32_t>(st, 0);  // attachments
  put<uint32_t>(st, 0);  // metadata
  put<uint32_t>(st, 0);  // chunks
  put<uint64_t>(st, first_ns_);
  put<uint64_t>(st, last_ns_);
  put<uint32_t>(st, static_cast<uint32_t>(channels_.size() * (sizeof(uint16_t) + sizeof(uint64_t))));
  for (const Channel& c : channels_) {
    put<uint16_t>(st, c.id);
    put<uint64_t>(st, c.messages);
  }
  write_record(kStatistics, st);
  groups.push_back({kStatistics, start, offset_ - start});
  const uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    std::vector<uint8_t> b;
    put<uint8_t>(b, g.opcode);
    put<uint64_t>(b, g.start);
    put<uint64_t>(b, g.length);
    write_record(kSummaryOffset, b);
  }
  std::vector<uint8_t> footer;
  put<uint64_t>(footer, summary_start);
  put<uint64_t>(footer, summary_offset_start);
  put<uint32_t>(footer, 0);  // summary CRC 0: not computed
  write_record(kFooter, footer);
  const bool ok = std::fwrite(kMagic, 1, sizeof kMagic, file_) == sizeof kMagic;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (!ok || rc != 0) throw RuntimeFailure("cannot write " + path_.string() + ": " + std::strerror(errno));
}

}  // namespace hapticd::record
