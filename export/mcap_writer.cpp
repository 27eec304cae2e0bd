#include "export/mcap_writer.hpp"

#include <zstd.h>

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace wmsim::mcap {
namespace {

// Little-endian fields, appended.
void put_u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
template <typename T>
void put_le(std::string& s, T v) {
  char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i)
    b[i] = static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFu);
  s.append(b, sizeof(T));
}
void put_u16(std::string& s, std::uint16_t v) { put_le(s, v); }
void put_u32(std::string& s, std::uint32_t v) { put_le(s, v); }
void put_u64(std::string& s, std::uint64_t v) { put_le(s, v); }
void put_string(std::string& s, std::string_view v) {
  if (v.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("mcap: a string of more than 4 GiB");
  put_u32(s, static_cast<std::uint32_t>(v.size()));
  s.append(v);
}
// Overwrites the 8-byte record length at `at` (just after the opcode) with the bytes that follow it
// in s, plus `more` written after s from another buffer.
void patch_length(std::string& s, std::size_t record_start, std::uint64_t more = 0) {
  const std::uint64_t len = s.size() - record_start - 9 + more;
  for (std::size_t i = 0; i < 8; ++i) s[record_start + 1 + i] = static_cast<char>((len >> (8 * i)) & 0xFFu);
}
// Starts a record (opcode, length to patch) at the end of s; returns where it starts.
std::size_t begin_record(std::string& s, Op op) {
  const std::size_t at = s.size();
  put_u8(s, static_cast<std::uint8_t>(op));
  put_u64(s, 0);
  return at;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  // zlib takes at most uInt bytes a call.
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), std::numeric_limits<uInt>::max());
    crc = static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

void Output::write(std::string_view bytes) {
  put(bytes);
  offset_ += bytes.size();
  crc_ = mcap::crc32(bytes, crc_);
}

void FileOutput::put(std::string_view b) {
  if (b.empty()) return;
  if (std::fwrite(b.data(), 1, b.size(), f_) != b.size())
    throw std::runtime_error(name_ + ": cannot write (" + std::strerror(errno) + ")");
}

Writer::Writer(Output& out, Options options) : out_(out), options_(std::move(options)) {
  if (options_.compression != "" && options_.compression != "zstd") {
    throw std::invalid_argument("mcap: compression '" + options_.compression +
                                "' is not written; allowed: zstd or none");
  }
  reserve_chunk();
  // The magic and the Header first: a write that fails ends the constructor with nothing
  // started. Then the compression context and the chunk thread, the last thing that can throw.
  out_.write(kMagic);
  scratch_.clear();
  const std::size_t at = begin_record(scratch_, Op::header);
  put_string(scratch_, options_.profile);
  put_string(scratch_, options_.library);
  patch_length(scratch_, at);
  out_.write(scratch_);
  if (options_.compression == "zstd") {
    zstd_ = ZSTD_createCCtx();
    if (!zstd_) throw std::bad_alloc();
  }
  try {
    chunk_thread_ = std::thread([this] { chunk_thread_loop(); });
  } catch (...) {
    if (zstd_) ZSTD_freeCCtx(zstd_);
    zstd_ = nullptr;
    throw;
  }
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (finished_) throw std::logic_error("mcap: add_schema after finish");
  if (schemas_.size() >= 0xFFFEu) throw std::length_error("mcap: too many schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::string rec;
  const std::size_t at = begin_record(rec, Op::schema);
  put_u16(rec, id);
  put_string(rec, name);
  put_string(rec, encoding);
  put_string(rec, data);
  patch_length(rec, at);
  chunk_records_.append(rec);
  schemas_.push_back(std::move(rec));
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const std::vector<std::pair<std::string, std::string>>& metadata) {
  if (finished_) throw std::logic_error("mcap: add_channel after finish");
  if (schema_id > schemas_.size())
    throw std::invalid_argument("mcap: channel " + std::string(topic) + ": no schema " + std::to_string(schema_id));
  if (channels_.size() >= 0xFFFEu) throw std::length_error("mcap: too many channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  std::string rec;
  const std::size_t at = begin_record(rec, Op::channel);
  put_u16(rec, id);
  put_u16(rec, schema_id);
  put_string(rec, topic);
  put_string(rec, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_string(rec, map);  // a map: its byte length, then the pairs
  patch_length(rec, at);
  chunk_records_.append(rec);
  channels_.push_back({std::move(rec), 0});
  chunk_index_.resize(channels_.size());
  return id;
}

void Writer::write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                           std::string_view data) {
  if (finished_) throw std::logic_error("mcap: write_message after finish");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("mcap: no channel " + std::to_string(channel_id));
  ChannelInfo& ch = channels_[channel_id - 1];
  if (ch.messages > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("mcap: more than 2^32 messages on a channel");
  const std::uint64_t offset = chunk_records_.size();
  put_u8(chunk_records_, static_cast<std::uint8_t>(Op::message));
  put_u64(chunk_records_, 2 + 4 + 8 + 8 + data.size());
  put_u16(chunk_records_, channel_id);
  put_u32(chunk_records_, static_cast<std::uint32_t>(ch.messages));
  put_u64(chunk_records_, log_time);
  put_u64(chunk_records_, publish_time);
  chunk_records_.append(data);
  chunk_index_[channel_id - 1].emplace_back(log_time, offset);
  ++ch.messages;
  if (message_count_ == 0 || log_time < start_time_) start_time_ = log_time;
  if (message_count_ == 0 || log_time > end_time_) end_time_ = log_time;
  ++message_count_;
  if (!chunk_has_messages_ || log_time < chunk_start_) chunk_start_ = log_time;
  if (!chunk_has_messages_ || log_time > chunk_end_) chunk_end_ = log_time;
  chunk_has_messages_ = true;
  if (chunk_records_.size() >= options_.chunk_bytes) flush_chunk();
}

void Writer::reserve_chunk() {
  // A chunk closes once past chunk_bytes: room for the message that crosses it, mostly.
  chunk_records_.reserve(options_.chunk_bytes + options_.chunk_bytes / 8 + 4096);
}

void Writer::flush_chunk() {
  if (chunk_records_.empty()) return;
  wait_for_chunk_thread();
  // The chunk thread is idle: the open chunk becomes its, and its emptied buffers the next open
  // chunk's.
  std::swap(handed_.records, chunk_records_);
  std::swap(handed_.index, chunk_index_);
  handed_.start = chunk_start_;
  handed_.end = chunk_end_;
  handed_.has_messages = chunk_has_messages_;
  chunk_records_.clear();
  reserve_chunk();
  chunk_index_.resize(channels_.size());
  chunk_has_messages_ = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  changed_.notify_all();
}

void Writer::wait_for_chunk_thread() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !pending_; });
  if (chunk_error_) std::rethrow_exception(chunk_error_);
}

void Writer::chunk_thread_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return pending_ || stopping_; });
    if (pending_) {
      lock.unlock();
      try {
        if (!chunk_error_) write_chunk(handed_);
      } catch (...) {
        chunk_error_ = std::current_exception();
      }
      lock.lock();
      pending_ = false;
      changed_.notify_all();
      continue;
    }
    return;  // stopping, and nothing handed over
  }
}

void Writer::stop_chunk_thread() {
  if (!chunk_thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  chunk_thread_.join();
}

Writer::~Writer() {
  stop_chunk_thread();
  if (zstd_) ZSTD_freeCCtx(zstd_);
}

void Writer::write_chunk(Chunk& chunk) {
  const bool zstd = options_.compression == "zstd";
  const std::string& stored = zstd ? compressed_ : chunk.records;
  if (zstd) {
    compressed_.resize(ZSTD_compressBound(chunk.records.size()));
    const std::size_t n = ZSTD_compressCCtx(zstd_, compressed_.data(), compressed_.size(), chunk.records.data(),
                                            chunk.records.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    compressed_.resize(n);
  }
  ChunkIndex ci{chunk.has_messages ? chunk.start : 0,
                chunk.has_messages ? chunk.end : 0,
                out_.offset(),
                0,
                0,
                chunk.records.size(),
                stored.size(),
                {}};
  chunk_scratch_.clear();
  const std::size_t at = begin_record(chunk_scratch_, Op::chunk);
  put_u64(chunk_scratch_, ci.start_time);
  put_u64(chunk_scratch_, ci.end_time);
  put_u64(chunk_scratch_, chunk.records.size());        // uncompressed size
  put_u32(chunk_scratch_, mcap::crc32(chunk.records));  // of the uncompressed records
  put_string(chunk_scratch_, zstd ? "zstd" : "");
  put_u64(chunk_scratch_, stored.size());
  // The length field counts the records too, which are written straight from their buffer.
  patch_length(chunk_scratch_, at, stored.size());
  out_.write(chunk_scratch_);
  out_.write(stored);
  ci.chunk_length = out_.offset() - ci.chunk_offset;

  // One Message Index record per channel with messages here, in channel order, entries by log time.
  const std::uint64_t index_start = out_.offset();
  for (std::size_t c = 0; c < chunk.index.size(); ++c) {
    auto& entries = chunk.index[c];
    if (entries.empty()) continue;
    if (!std::is_sorted(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; }))
      std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    ci.index_offsets.emplace_back(static_cast<std::uint16_t>(c + 1), out_.offset());
    chunk_scratch_.clear();
    const std::size_t r = begin_record(chunk_scratch_, Op::message_index);
    put_u16(chunk_scratch_, static_cast<std::uint16_t>(c + 1));
    put_u32(chunk_scratch_, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      put_u64(chunk_scratch_, t);
      put_u64(chunk_scratch_, off);
    }
    patch_length(chunk_scratch_, r);
    out_.write(chunk_scratch_);
    entries.clear();
  }
  ci.index_length = out_.offset() - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk.records.clear();
}

void Writer::finish() {
  if (finished_) throw std::logic_error("mcap: finish called twice");
  flush_chunk();
  wait_for_chunk_thread();
  stop_chunk_thread();
  finished_ = true;

  scratch_.clear();
  const std::size_t at = begin_record(scratch_, Op::data_end);
  put_u32(scratch_, out_.crc());  // every byte from the leading magic up to here
  patch_length(scratch_, at);
  out_.write(scratch_);

  // The summary: one group per record type, each remembered for its Summary Offset record.
  out_.reset_crc();
  const std::uint64_t summary_start = out_.offset();
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, auto&& write_records) {
    const std::uint64_t start = out_.offset();
    write_records();
    if (out_.offset() > start) groups.push_back({op, start, out_.offset() - start});
  };
  group(Op::schema, [&] {
    for (const std::string& s : schemas_) out_.write(s);
  });
  group(Op::channel, [&] {
    for (const ChannelInfo& c : channels_) out_.write(c.record);
  });
  group(Op::statistics, [&] {
    scratch_.clear();
    const std::size_t r = begin_record(scratch_, Op::statistics);
    put_u64(scratch_, message_count_);
    put_u16(scratch_, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(scratch_, static_cast<std::uint32_t>(channels_.size()));
    put_u32(scratch_, 0);  // attachments
    put_u32(scratch_, 0);  // metadata
    put_u32(scratch_, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put_u64(scratch_, start_time_);
    put_u64(scratch_, end_time_);
    put_u32(scratch_, static_cast<std::uint32_t>(channels_.size() * 10));
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      put_u16(scratch_, static_cast<std::uint16_t>(c + 1));
      put_u64(scratch_, channels_[c].messages);
    }
    patch_length(scratch_, r);
    out_.write(scratch_);
  });
  group(Op::chunk_index, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      scratch_.clear();
      const std::size_t r = begin_record(scratch_, Op::chunk_index);
      put_u64(scratch_, ci.start_time);
      put_u64(scratch_, ci.end_time);
      put_u64(scratch_, ci.chunk_offset);
      put_u64(scratch_, ci.chunk_length);
      put_u32(scratch_, static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
      for (const auto& [channel, offset] : ci.index_offsets) {
        put_u16(scratch_, channel);
        put_u64(scratch_, offset);
      }
      put_u64(scratch_, ci.index_length);
      put_string(scratch_, options_.compression);
      put_u64(scratch_, ci.stored_size);  // compressed size
      put_u64(scratch_, ci.records_size);
      patch_length(scratch_, r);
      out_.write(scratch_);
    }
  });

  const std::uint64_t summary_offset_start = out_.offset();
  for (const Group& g : groups) {
    scratch_.clear();
    const std::size_t r = begin_record(scratch_, Op::summary_offset);
    put_u8(scratch_, static_cast<std::uint8_t>(g.op));
    put_u64(scratch_, g.start);
    put_u64(scratch_, g.length);
    patch_length(scratch_, r);
    out_.write(scratch_);
  }

  // The Footer's CRC covers the summary, the summary offsets and the Footer up to the CRC itself.
  scratch_.clear();
  put_u8(scratch_, static_cast<std::uint8_t>(Op::footer));
  put_u64(scratch_, 8 + 8 + 4);
  put_u64(scratch_, summary_start);
  put_u64(scratch_, summary_offset_start);
  const std::uint32_t summary_crc = mcap::crc32(scratch_, out_.crc());
  put_u32(scratch_, summary_crc);
  out_.write(scratch_);
  out_.write(kMagic);
}

}  // namespace wmsim::mcap
