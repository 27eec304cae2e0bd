#pragma once
// An MCAP writer (https://mcap.dev/spec, major version 0): records stream out as they are made;
// messages go into Chunk records of about Options::chunk_bytes (zstd-compressed unless the
// options say none), each followed by its
// Message Index records; finish() writes DataEnd (the data section's CRC-32), the summary section
// (Schema, Channel, Statistics and Chunk Index records), one Summary Offset record per group of
// the summary and the Footer (with the summary's CRC-32), so a reader seeks to any time at once.
//
// The output is a pure function of the calls: no clocks, no addresses, no hash order. Buffers
// (the chunk, its message indexes) are kept and reused from one chunk to the next. A closed chunk
// is compressed and written by a thread of the writer's own while the next one fills, in the
// order the chunks were closed, so the bytes are those of writing it at once.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <string_view>
#include <utility>
#include <vector>

struct ZSTD_CCtx_s;
typedef struct ZSTD_CCtx_s ZSTD_CCtx;

namespace wmsim::mcap {

// Record opcodes (the spec's "Opcodes" table).
enum class Op : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  statistics = 0x0B,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

// CRC-32 (ISO-HDLC, as zlib) of bytes, continuing from crc (0 to start).
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

// Where the bytes go. Tracks the offset and the running CRC-32 of what passed through.
class Output {
 public:
  virtual ~Output() = default;
  void write(std::string_view bytes);
  std::uint64_t offset() const { return offset_; }
  std::uint32_t crc() const { return crc_; }
  void reset_crc() { crc_ = 0; }

 protected:
  virtual void put(std::string_view bytes) = 0;

 private:
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;
};

// Into a string (tests, small files).
class StringOutput final : public Output {
 public:
  const std::string& bytes() const { return bytes_; }

 private:
  void put(std::string_view b) override { bytes_.append(b); }
  std::string bytes_;
};

// Into an open stdio file; std::runtime_error naming `name` when a write fails.
class FileOutput final : public Output {
 public:
  FileOutput(std::FILE* f, std::string name) : f_(f), name_(std::move(name)) {}

 private:
  void put(std::string_view b) override;
  std::FILE* f_;
  std::string name_;
};

class Writer {
 public:
  struct Options {
    std::string profile;                 ///< Header.profile ("" : none of the well-known profiles)
    std::string library;                 ///< Header.library, e.g. "wmsim 0.1.0"
    std::size_t chunk_bytes = 1u << 20;  ///< a chunk is closed once its records reach this size
    // Chunk compression: "zstd" (what MCAP readers and Foxglove read; JSON messages shrink about
    // tenfold) or "" (none).
    std::string compression = "zstd";
    int zstd_level = 3;  ///< zstd's default trade of speed for size
  };

  // Writes the magic and the Header.
  Writer(Output& out, Options options);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids count from 1 in the order of the calls (0 is no schema). Records go into the current
  // chunk, ahead of any message that uses them, and into the summary.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::vector<std::pair<std::string, std::string>>& metadata = {});

  // A Message record on a channel of add_channel; its sequence number is the channel's count so far.
  void write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                     std::string_view data);

  // Closes the open chunk and writes DataEnd, the summary, the summary offsets, the Footer and the
  // closing magic. No call may follow.
  void finish();

  std::uint64_t message_count() const { return message_count_; }
  std::uint32_t channel_count() const { return static_cast<std::uint32_t>(channels_.size()); }
  // After finish() (until then the chunk thread may be adding to it).
  std::uint32_t chunk_count() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }

 private:
  struct ChannelInfo {
    std::string record;  ///< its Channel record, for the summary
    std::uint64_t messages = 0;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length, index_length, records_size, stored_size;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
  };
  // A closed chunk: its records, its message index per channel (log time, offset) and times.
  struct Chunk {
    std::string records;
    std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;
    std::uint64_t start = 0, end = 0;
    bool has_messages = false;
  };
  // Hands the open chunk to the chunk thread, which compresses and writes it (with its message
  // indexes) while the next one fills: the file's bytes are those of writing it here.
  void flush_chunk();
  void reserve_chunk();            // room in the open chunk (a no-op once the buffer has it)
  void write_chunk(Chunk& chunk);  // on the chunk thread
  // Waits until the chunk thread has written what it was given; rethrows its failure.
  void wait_for_chunk_thread();
  void chunk_thread_loop();
  void stop_chunk_thread();

  Output& out_;
  Options options_;
  bool finished_ = false;
  std::vector<std::string> schemas_;  ///< Schema records, for the summary
  std::vector<ChannelInfo> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;

  // The open chunk.
  std::string chunk_records_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  ///< per channel: (log time, offset)
  std::string scratch_;                                                            ///< one record being built

  // The chunk thread: the one chunk handed to it (pending_), its own buffers, its failure. Until
  // finish it alone writes to out_ and chunk_indexes_.
  std::thread chunk_thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool pending_ = false, stopping_ = false;
  Chunk handed_;
  std::exception_ptr chunk_error_;
  std::string compressed_;     ///< the chunk's records, compressed
  std::string chunk_scratch_;  ///< a record being built there
  ZSTD_CCtx* zstd_ = nullptr;
};

}  // namespace wmsim::mcap
