#include "export/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <zstd.h>

#include <string>

#include "tests/export/mcap_reader.hpp"

namespace wmsim::mcap {
namespace {

using test::Cursor;
using test::records;

constexpr std::string_view kMagicBytes{"\x89\x4D\x43\x41\x50\x30\x0D\x0A", 8};

std::string small_file(std::size_t chunk_bytes, int messages, const std::string& compression = "") {
  StringOutput out;
  Writer w(out, {"", "wmsim test", chunk_bytes, compression, 3});
  const std::uint16_t schema = w.add_schema("test.Point", "jsonschema", R"({"type":"object"})");
  const std::uint16_t a = w.add_channel(schema, "/a", "json", {{"k", "v"}});
  const std::uint16_t b = w.add_channel(schema, "/b", "json");
  for (int i = 0; i < messages; ++i) {
    const std::string data = "{\"i\":" + std::to_string(i) + "}";
    w.write_message(i % 3 == 2 ? b : a, 1000u * static_cast<std::uint64_t>(i), 1000u * static_cast<std::uint64_t>(i),
                    data);
  }
  w.finish();
  return out.bytes();
}

TEST(Crc32, MatchesTheCheckValueOfCrc32IsoHdlc) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(crc32(""), 0u);
  // Continued over pieces, the same as at once.
  EXPECT_EQ(crc32("6789", crc32("12345")), 0xCBF43926u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(McapWriter, AnEmptyFileIsMagicHeaderDataEndSummaryFooterMagicByteForByte) {
  StringOutput out;
  Writer w(out, {"", "L", 1024, "", 3});
  w.finish();
  const std::string& f = out.bytes();
  ASSERT_GE(f.size(), 16u);
  EXPECT_EQ(f.substr(0, 8), kMagicBytes);
  EXPECT_EQ(f.substr(f.size() - 8), kMagicBytes);
  // Header: opcode 1, length 9 (two strings: "" and "L").
  const std::string header(
      "\x01\x09\0\0\0\0\0\0\0"
      "\0\0\0\0"
      "\x01\0\0\0L",
      18);
  EXPECT_EQ(f.substr(8, 18), header);
  // DataEnd: opcode 0x0F, length 4, the CRC of everything before it.
  Cursor c{f, 26};
  EXPECT_EQ(c.u8(), 0x0F);
  EXPECT_EQ(c.u64(), 4u);
  EXPECT_EQ(c.u32(), crc32(std::string_view(f).substr(0, 26)));
  const std::size_t summary = c.at;
  // Only a Statistics record in the summary (no schema, channel or chunk), and its offset record.
  const test::Footer ft = test::footer(f);
  EXPECT_EQ(ft.summary_start, summary);
  const auto sum = records(f, summary, ft.summary_offset_start);
  ASSERT_EQ(sum.size(), 1u);
  EXPECT_EQ(sum[0].op, 0x0B);
  EXPECT_EQ(sum[0].body.size(), 8u + 2 + 4 + 4 + 4 + 4 + 8 + 8 + 4);
  const auto offs = records(f, ft.summary_offset_start, f.size() - 8 - 29);
  ASSERT_EQ(offs.size(), 1u);
  Cursor o{offs[0].body};
  EXPECT_EQ(o.u8(), 0x0B);
  EXPECT_EQ(o.u64(), summary);
  EXPECT_EQ(o.u64(), sum[0].body.size() + 9);
  // The footer CRC: from the summary start through the footer's summary_offset_start field.
  EXPECT_EQ(ft.summary_crc, crc32(std::string_view(f).substr(summary, f.size() - 8 - 4 - summary)));
}

TEST(McapWriter, MessageRecordLayoutInsideAChunk) {
  StringOutput out;
  Writer w(out, {"", "", 1u << 20, "", 3});
  const std::uint16_t s = w.add_schema("S", "jsonschema", "{}");
  const std::uint16_t ch = w.add_channel(s, "/t", "json");
  EXPECT_EQ(s, 1);
  EXPECT_EQ(ch, 1);
  w.write_message(ch, 0x0102030405060708ull, 7, "xy");
  w.finish();
  const std::string& f = out.bytes();
  const auto data = records(f, 8, f.size() - 8);
  // Header, Chunk, MessageIndex, DataEnd, then the summary.
  ASSERT_GE(data.size(), 4u);
  EXPECT_EQ(data[0].op, 0x01);
  ASSERT_EQ(data[1].op, 0x06);
  EXPECT_EQ(data[2].op, 0x07);
  EXPECT_EQ(data[3].op, 0x0F);
  Cursor c{data[1].body};
  EXPECT_EQ(c.u64(), 0x0102030405060708ull);  // start
  EXPECT_EQ(c.u64(), 0x0102030405060708ull);  // end
  const std::uint64_t size = c.u64();
  const std::uint32_t crc = c.u32();
  EXPECT_EQ(c.str(), "");
  const std::string_view inner = c.bytes(c.u64());
  EXPECT_TRUE(c.done());
  EXPECT_EQ(inner.size(), size);
  EXPECT_EQ(crc, crc32(inner));
  const auto in = records(inner, 0, inner.size());
  ASSERT_EQ(in.size(), 3u);  // Schema, Channel, Message
  EXPECT_EQ(in[0].op, 0x03);
  EXPECT_EQ(in[1].op, 0x04);
  const std::string message(
      "\x05\x18\0\0\0\0\0\0\0"
      "\x01\0"
      "\0\0\0\0"
      "\x08\x07\x06\x05\x04\x03\x02\x01"
      "\x07\0\0\0\0\0\0\0"
      "xy",
      33);
  EXPECT_EQ(inner.substr(in[2].offset), message);
  // The message index points at the message inside the chunk's records.
  Cursor mi{data[2].body};
  EXPECT_EQ(mi.u16(), 1);
  EXPECT_EQ(mi.u32(), 16u);
  EXPECT_EQ(mi.u64(), 0x0102030405060708ull);
  EXPECT_EQ(mi.u64(), in[2].offset);
}

TEST(McapWriter, ChunksCloseAtTheirSizeAndTheSummaryPointsAtEveryRecord) {
  const std::string f = small_file(256, 100);
  const std::string_view v(f);
  const test::Footer ft = test::footer(f);
  EXPECT_EQ(ft.summary_crc, crc32(v.substr(ft.summary_start, f.size() - 8 - 4 - ft.summary_start)));
  // DataEnd ends the data section and holds its CRC.
  Cursor de{v, ft.summary_start - 13};
  ASSERT_EQ(de.u8(), 0x0F);
  ASSERT_EQ(de.u64(), 4u);
  EXPECT_EQ(de.u32(), crc32(v.substr(0, ft.summary_start - 13)));

  const auto offsets = records(f, ft.summary_offset_start, f.size() - 8 - 29);
  std::map<int, std::pair<std::uint64_t, std::uint64_t>> groups;
  for (const auto& r : offsets) {
    ASSERT_EQ(r.op, 0x0E);
    Cursor c{r.body};
    const int op = c.u8();
    const std::uint64_t start = c.u64();
    groups[op] = {start, c.u64()};
  }
  ASSERT_EQ(groups.size(), 4u);  // schemas, channels, statistics, chunk indexes
  for (const auto& [op, range] : groups) {
    for (const auto& r : records(f, range.first, range.first + range.second)) EXPECT_EQ(r.op, op);
  }
  // Statistics.
  const auto stats = records(f, groups[0x0B].first, groups[0x0B].first + groups[0x0B].second);
  ASSERT_EQ(stats.size(), 1u);
  Cursor st{stats[0].body};
  EXPECT_EQ(st.u64(), 100u);
  EXPECT_EQ(st.u16(), 1u);
  EXPECT_EQ(st.u32(), 2u);
  st.u32();
  st.u32();
  const std::uint32_t chunks = st.u32();
  EXPECT_GT(chunks, 5u);  // 100 messages of ~40 bytes in 256-byte chunks
  EXPECT_EQ(st.u64(), 0u);
  EXPECT_EQ(st.u64(), 99000u);
  EXPECT_EQ(st.u32(), 20u);
  EXPECT_EQ(st.u16(), 1);
  EXPECT_EQ(st.u64(), 67u);  // i % 3 != 2
  EXPECT_EQ(st.u16(), 2);
  EXPECT_EQ(st.u64(), 33u);

  // Every chunk index points at a chunk whose messages its message indexes find.
  const auto cis = records(f, groups[0x08].first, groups[0x08].first + groups[0x08].second);
  ASSERT_EQ(cis.size(), chunks);
  std::uint64_t seen = 0, last_end = 0;
  for (const auto& r : cis) {
    Cursor c{r.body};
    const std::uint64_t t0 = c.u64(), t1 = c.u64(), off = c.u64(), len = c.u64();
    EXPECT_LE(t0, t1);
    EXPECT_GE(t0, last_end);
    last_end = t1;
    const std::uint32_t map_len = c.u32();
    std::vector<std::pair<std::uint16_t, std::uint64_t>> idx;
    for (std::uint32_t k = 0; k < map_len / 10; ++k) {
      const std::uint16_t ch = c.u16();
      idx.emplace_back(ch, c.u64());
    }
    const std::uint64_t index_len = c.u64();
    EXPECT_EQ(c.str(), "");
    const std::uint64_t compressed = c.u64(), uncompressed = c.u64();
    EXPECT_TRUE(c.done());
    EXPECT_EQ(compressed, uncompressed);
    const auto chunk = records(f, off, off + len);
    ASSERT_EQ(chunk.size(), 1u);
    ASSERT_EQ(chunk[0].op, 0x06);
    Cursor cc{chunk[0].body};
    EXPECT_EQ(cc.u64(), t0);
    EXPECT_EQ(cc.u64(), t1);
    EXPECT_EQ(cc.u64(), uncompressed);
    const std::uint32_t crc = cc.u32();
    cc.str();
    const std::string_view inner = cc.bytes(cc.u64());
    EXPECT_EQ(crc, crc32(inner));
    // All but the last chunk reached the size.
    if (&r != &cis.back()) {
      EXPECT_GE(inner.size(), 256u);
    }
    // The message index records follow the chunk back to back.
    const auto mis = records(f, off + len, off + len + index_len);
    ASSERT_EQ(mis.size(), idx.size());
    for (std::size_t k = 0; k < mis.size(); ++k) {
      EXPECT_EQ(mis[k].offset, idx[k].second);
      Cursor m{mis[k].body};
      EXPECT_EQ(m.u16(), idx[k].first);
      const std::uint32_t n = m.u32() / 16;
      for (std::uint32_t e = 0; e < n; ++e) {
        const std::uint64_t t = m.u64(), o = m.u64();
        const auto rec = records(inner, o, o + 9 + Cursor{inner, o + 1}.u64());
        ASSERT_EQ(rec.size(), 1u);
        ASSERT_EQ(rec[0].op, 0x05);
        Cursor msg{rec[0].body};
        EXPECT_EQ(msg.u16(), idx[k].first);
        msg.u32();
        EXPECT_EQ(msg.u64(), t);
        ++seen;
      }
    }
  }
  EXPECT_EQ(seen, 100u);
}

TEST(McapWriter, SequenceNumbersCountPerChannel) {
  const std::string f = small_file(1u << 20, 6);
  const test::Footer ft = test::footer(f);
  const auto data = records(f, 8, ft.summary_start);
  ASSERT_EQ(data[1].op, 0x06);
  Cursor c{data[1].body};
  c.bytes(8 + 8 + 8 + 4);
  c.str();
  const std::string_view inner = c.bytes(c.u64());
  std::vector<std::pair<int, std::uint32_t>> seq;
  for (const auto& r : records(inner, 0, inner.size())) {
    if (r.op != 0x05) continue;
    Cursor m{r.body};
    const int ch = m.u16();
    seq.emplace_back(ch, m.u32());
  }
  const std::vector<std::pair<int, std::uint32_t>> expected{{1, 0}, {1, 1}, {2, 0}, {1, 2}, {1, 3}, {2, 1}};
  EXPECT_EQ(seq, expected);
}

TEST(McapWriter, TheSameCallsGiveTheSameBytes) {
  EXPECT_EQ(small_file(300, 500), small_file(300, 500));
  EXPECT_NE(small_file(300, 500), small_file(3000, 500));  // other chunk boundaries
}

TEST(McapWriter, MisuseIsRefused) {
  StringOutput out;
  Writer w(out, {"", "", 1024, "", 3});
  EXPECT_THROW(w.add_channel(1, "/x", "json"), std::invalid_argument);  // no schema 1 yet
  EXPECT_THROW(w.write_message(1, 0, 0, "{}"), std::invalid_argument);
  const std::uint16_t ch = w.add_channel(0, "/x", "json");  // schemaless is allowed
  w.write_message(ch, 0, 0, "{}");
  w.finish();
  EXPECT_THROW(w.finish(), std::logic_error);
  EXPECT_THROW(w.write_message(ch, 0, 0, "{}"), std::logic_error);
}

// The chunk records (opcode 0x06) of a file, in order.
std::vector<std::string_view> chunk_bodies(const std::string& f) {
  std::vector<std::string_view> out;
  for (const auto& r : records(f, 8, f.size() - 8)) {
    if (r.op == 0x06) out.push_back(r.body);
    if (r.op == 0x0F) break;  // DataEnd: the summary follows
  }
  return out;
}

TEST(McapWriter, ZstdChunksHoldTheSameRecordsWithTheCrcOfTheUncompressed) {
  const std::string plain = small_file(4096, 2000), packed = small_file(4096, 2000, "zstd");
  EXPECT_LT(packed.size(), plain.size() * 3 / 4);  // repetitive records compress
  const auto a = chunk_bodies(plain), b = chunk_bodies(packed);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    Cursor ca{a[i]}, cb{b[i]};
    EXPECT_EQ(ca.u64(), cb.u64());  // start
    EXPECT_EQ(ca.u64(), cb.u64());  // end
    const std::uint64_t size = cb.u64();
    EXPECT_EQ(ca.u64(), size);
    const std::uint32_t crc = cb.u32();
    EXPECT_EQ(ca.u32(), crc);
    EXPECT_EQ(ca.str(), "");
    EXPECT_EQ(cb.str(), "zstd");
    const std::string_view records_plain = ca.bytes(ca.u64());
    const std::string_view stored = cb.bytes(cb.u64());
    EXPECT_TRUE(cb.done());
    std::string unpacked(size, '\0');
    const std::size_t n = ZSTD_decompress(unpacked.data(), unpacked.size(), stored.data(), stored.size());
    ASSERT_FALSE(ZSTD_isError(n)) << ZSTD_getErrorName(n);
    ASSERT_EQ(n, size);
    EXPECT_EQ(unpacked, records_plain);
    EXPECT_EQ(crc32(unpacked), crc);
  }
  // The same bytes every time, and an unknown compression refused.
  EXPECT_EQ(packed, small_file(4096, 2000, "zstd"));
  StringOutput out;
  EXPECT_THROW(Writer(out, {"", "", 1024, "lz4", 3}), std::invalid_argument);
}

}  // namespace
}  // namespace wmsim::mcap
