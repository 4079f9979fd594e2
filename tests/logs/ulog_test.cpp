// The ULog reader: shipped logs against independently established values, synthetic logs for every
// message type, and every corrupt-input path.
#include "logs/ulog.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "tests/logs/ulog_writer.h"
#include "tests/shipped_data.h"

namespace helisim::logs {
namespace {

using test_util::Pack;
using test_util::ULogWriter;
namespace fs = std::filesystem;

using test_data::DataDir;
using test_data::FixtureDir;

std::vector<std::uint8_t> Slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

ulog::ULogContents Collect(const std::vector<std::uint8_t>& b, bool keep_all = true) {
  return ulog::CollectULogTopicsBytes(b.data(), b.size(), "test.ulg",
                                      [keep_all](const std::string&, std::uint8_t) { return keep_all; });
}

const ulog::ULogContents::TopicInfo* Topic(const ulog::ULogContents& c, const std::string& t, int multi = 0) {
  for (const auto& ti : c.topics)
    if (ti.sub.topic == t && ti.sub.multi_id == multi) return &ti;
  return nullptr;
}

// Reference values obtained independently of this reader by a throwaway Python script that walks
// the files with `struct` only (16-byte header; then u16 size, u8 type; 'A' -> msg_id/topic, 'D' ->
// msg_id and the u64 timestamp at payload offset 2, counted per (topic, multi_id) in file order).
struct TopicRef {
  const char* topic;
  std::uint64_t count, first_us, last_us;
};
struct LogRef {
  const char* file;
  std::uint64_t start_us, subscriptions, data_messages, texts;
  std::vector<TopicRef> topics;
};
const std::vector<LogRef>& Refs() {
  static const std::vector<LogRef> r = {
      {"px4/sample_log_small.ulg",
       20309082,
       72u,
       14604u,
       3u,
       {{"sensor_combined", 1298u, 20326716uLL, 26822868uLL},
        {"vehicle_magnetometer", 319u, 20310847uLL, 26810846uLL},
        {"vehicle_gps_position", 32u, 20471648uLL, 26658637uLL},
        {"actuator_outputs", 65u, 20305329uLL, 26727997uLL}}},
      {"px4/sample_px4_events.ulg",
       1710773350346000,
       84u,
       29480u,
       18u,
       {{"sensor_combined", 7783u, 1710773350354000uLL, 1710773381482000uLL},
        {"vehicle_magnetometer", 459u, 1710773350318000uLL, 1710773381462000uLL},
        {"vehicle_gps_position", 583u, 1710773351206000uLL, 1710773381470000uLL},
        {"actuator_outputs", 313u, 1710773350354000uLL, 1710773381454000uLL}}},
      {"rflymad-hil/TestCase_1_2000000000.ulg",
       38915000,
       76u,
       53059u,
       8u,
       {{"sensor_combined", 4950u, 39124327uLL, 61449099uLL},
        {"vehicle_magnetometer", 983u, 39120979uLL, 61433166uLL},
        {"vehicle_gps_position", 222u, 39036441uLL, 61392469uLL},
        {"rfly_ctrl_lxl", 222u, 39108808uLL, 61386622uLL},
        {"actuator_outputs", 4948u, 39128293uLL, 61449208uLL}}},
      {"rflymad-hil/TestCase_2_2000000001.ulg",
       35146538,
       76u,
       54088u,
       7u,
       {{"sensor_combined", 5060u, 35371506uLL, 57648768uLL},
        {"vehicle_magnetometer", 982u, 35368462uLL, 57645804uLL},
        {"vehicle_gps_position", 223u, 35287496uLL, 57584538uLL},
        {"rfly_ctrl_lxl", 221u, 35449197uLL, 57635511uLL},
        {"actuator_outputs", 5063u, 35371605uLL, 57652832uLL}}},
      {"rflymad-hil/TestCase_3_2000000002.ulg",
       35275194,
       76u,
       55341u,
       7u,
       {{"sensor_combined", 5204u, 35497074uLL, 57777796uLL},
        {"vehicle_magnetometer", 987u, 35482188uLL, 57763455uLL},
        {"vehicle_gps_position", 222u, 35477724uLL, 57773853uLL},
        {"rfly_ctrl_lxl", 221u, 35473360uLL, 57743431uLL},
        {"actuator_outputs", 5203u, 35497173uLL, 57777895uLL}}},
      {"rflymad-hil/TestCase_4_2000000003.ulg",
       35224342,
       77u,
       53639u,
       8u,
       {{"sensor_combined", 5007u, 35443289uLL, 57759559uLL},
        {"vehicle_magnetometer", 988u, 35432683uLL, 57752274uLL},
        {"vehicle_gps_position", 222u, 35421287uLL, 57723476uLL},
        {"rfly_ctrl_lxl", 222u, 35423619uLL, 57700963uLL},
        {"actuator_outputs", 5008u, 35443389uLL, 57759665uLL}}},
      {"rflymad-hil/TestCase_5_2000000004.ulg",
       34965546,
       77u,
       53144u,
       8u,
       {{"sensor_combined", 4953u, 35202268uLL, 57515332uLL},
        {"vehicle_magnetometer", 992u, 35195614uLL, 57495840uLL},
        {"vehicle_gps_position", 221u, 35181753uLL, 57482537uLL},
        {"rfly_ctrl_lxl", 222u, 35173191uLL, 57452014uLL},
        {"actuator_outputs", 4953u, 35202368uLL, 57515430uLL}}},
      {"rflymad-hil/TestCase_6_2000000005.ulg",
       35355587,
       77u,
       54337u,
       6u,
       {{"sensor_combined", 5087u, 35580060uLL, 57921009uLL},
        {"vehicle_magnetometer", 987u, 35561432uLL, 57909580uLL},
        {"vehicle_gps_position", 223u, 35572023uLL, 57913030uLL},
        {"rfly_ctrl_lxl", 222u, 35555819uLL, 57839606uLL},
        {"actuator_outputs", 5083u, 35580159uLL, 57921115uLL}}},
      {"rflymad-hil/TestCase_7_2000000006.ulg",
       35461811,
       76u,
       53092u,
       7u,
       {{"sensor_combined", 4959u, 35682569uLL, 57863374uLL},
        {"vehicle_magnetometer", 983u, 35679318uLL, 57855108uLL},
        {"vehicle_gps_position", 221u, 35618403uLL, 57846694uLL},
        {"rfly_ctrl_lxl", 221u, 35664365uLL, 57845290uLL},
        {"actuator_outputs", 4958u, 35682675uLL, 57863475uLL}}},
  };
  return r;
}

// The fixtures in tests/data (cut by scripts/cut_ulog.py, whose --count output these are: the same
// struct-only walk as above, written apart from this reader).
const std::vector<LogRef>& FixtureRefs() {
  static const std::vector<LogRef> r = {
      {"px4/sample_log_small.ulg",
       20309082,
       72u,
       14604u,
       3u,
       {{"sensor_combined", 1298u, 20326716uLL, 26822868uLL},
        {"vehicle_magnetometer", 319u, 20310847uLL, 26810846uLL},
        {"vehicle_gps_position", 32u, 20471648uLL, 26658637uLL},
        {"actuator_outputs", 65u, 20305329uLL, 26727997uLL}}},
      {"px4/sample_px4_events_cut.ulg",
       1710773350346000,
       13u,
       3661u,
       18u,
       {{"sensor_combined", 2126u, 1710773359346000uLL, 1710773367846000uLL},
        {"vehicle_magnetometer", 124u, 1710773359426000uLL, 1710773367726000uLL},
        {"vehicle_gps_position", 164u, 1710773359370000uLL, 1710773367846000uLL},
        {"actuator_motors", 85u, 1710773359354000uLL, 1710773367754000uLL}}},
      {"rflymad-hil/TestCase_1_cut.ulg",
       38915000,
       11u,
       9504u,
       8u,
       {{"sensor_combined", 2768u, 47915960uLL, 60412288uLL},
        {"vehicle_magnetometer", 548u, 47925611uLL, 60408800uLL},
        {"vehicle_gps_position", 124u, 47940421uLL, 60377359uLL},
        {"rfly_ctrl_lxl", 124u, 47979975uLL, 60379060uLL},
        {"actuator_outputs", 2767u, 47916057uLL, 60412388uLL}}},
      {"rflymad-hil/TestCase_2_cut.ulg",
       35146538,
       11u,
       7623u,
       7u,
       {{"sensor_combined", 2225u, 44648126uLL, 54444524uLL},
        {"vehicle_magnetometer", 432u, 44656755uLL, 54433270uLL},
        {"vehicle_gps_position", 97u, 44735921uLL, 54376237uLL},
        {"rfly_ctrl_lxl", 97u, 44725571uLL, 54406843uLL},
        {"actuator_outputs", 2228u, 44648224uLL, 54444624uLL}}},
  };
  return r;
}

// Always on the fixtures; on the whole shipped logs too when ../shared/data is beside the repository.
TEST(ULogShipped, CountsAndTimestampsMatchIndependentValues) {
  std::vector<std::pair<std::string, const LogRef*>> logs;
  for (const auto& r : FixtureRefs()) logs.emplace_back(FixtureDir() + "/" + r.file, &r);
  if (fs::exists(DataDir()))
    for (const auto& r : Refs()) logs.emplace_back(DataDir() + "/" + r.file, &r);
  else
    RecordProperty("shared_data", "absent: fixtures only");
  for (const auto& [path, rp] : logs) {
    const auto& r = *rp;
    SCOPED_TRACE(path);
    const auto c = ulog::CollectULogTopics(path, nullptr);
    EXPECT_TRUE(c.summary.header.magic_ok);
    EXPECT_EQ(c.summary.header.start_time_us, r.start_us);
    EXPECT_EQ(c.topics.size(), r.subscriptions);
    EXPECT_EQ(c.summary.data_messages, r.data_messages);
    EXPECT_EQ(c.summary.text_messages, r.texts);
    EXPECT_TRUE(c.summary.skipped.empty()) << c.summary.skipped.front().reason;
    EXPECT_EQ(c.summary.bytes, fs::file_size(path));
    for (const auto& t : r.topics) {
      const auto* ti = Topic(c, t.topic);
      ASSERT_NE(ti, nullptr) << t.topic;
      EXPECT_EQ(ti->count, t.count) << t.topic;
      EXPECT_EQ(ti->first_us, t.first_us) << t.topic;
      EXPECT_EQ(ti->last_us, t.last_us) << t.topic;
    }
  }
}

TEST(ULogShipped, FlattenedFieldsOfKnownTopics) {
  const std::string path = FixtureDir() + "/rflymad-hil/TestCase_1_cut.ulg";  // t_log 9..21.5 s
  const auto c =
      ulog::CollectULogTopics(path, [](const std::string& t, std::uint8_t) { return t == "sensor_combined"; });
  const auto* sc = Topic(c, "sensor_combined");
  ASSERT_NE(sc, nullptr);
  const auto& f = *sc->sub.format;
  // uint64_t timestamp;float[3] gyro_rad;uint32_t gyro_integral_dt;int32_t ...;float[3] accelerometer_m_s2;...
  EXPECT_EQ(f.FieldIndex("gyro_rad[2]"), 3);
  EXPECT_EQ(f.fields[static_cast<std::size_t>(f.FieldIndex("accelerometer_m_s2[0]"))].offset, 28u);
  EXPECT_EQ(f.FieldIndex("_padding0"), -1);
  EXPECT_EQ(f.FieldIndex("_padding0[0]"), -1);
  EXPECT_EQ(f.size, 48u);
  EXPECT_EQ(f.min_size, 45u);  // trailing uint8_t[3] _padding0 not logged
  const auto* s = c.Find("sensor_combined");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->rows(), 2768u);
  // hover (samples 200..2000, about 10..18 s): mean specific force z about -g
  double az = 0;
  for (std::size_t i = 200; i < 2000; ++i)
    az += s->at(i, static_cast<std::size_t>(s->FieldIndex("accelerometer_m_s2[2]")));
  EXPECT_NEAR(az / 1800.0, -9.8, 0.3);
  // a parameter change during the log has a time
  bool changed = false;
  for (const auto& [v, t] : c.parameters) changed = changed || t != 0;
  EXPECT_TRUE(changed);
  EXPECT_FALSE(c.default_parameters.empty());
}

// A small synthetic log exercising every message type.
ULogWriter Synthetic() {
  ULogWriter w(5000000);
  w.Info("char[5] sys_name", ULogWriter::Str("HELI!"));
  w.Info("uint32_t ver_sw_release", Pack()(std::uint32_t{0x010c0300}).b);
  w.MultiInfo("char[10] perf", "part one ", false);
  w.MultiInfo("char[10] perf", "part two", true);
  w.Format("vec2:float[2] xy;uint8_t[2] _padding0;");
  w.Format("demo:uint64_t timestamp;vec2[2] p;int16_t k;bool ok;uint8_t[3] _padding0;");
  w.ParamF("MC_ROLL_P", 6.5f);
  w.ParamI("SYS_HITL", 1);
  w.ParamF("MC_ROLL_P", 6.0f, 'Q', 2);
  w.Subscribe(0, 3, "demo");
  w.Subscribe(1, 4, "demo");
  for (int i = 0; i < 10; ++i) {
    Pack p;
    p(std::uint64_t(5000000 + 10000 * i))(1.0f * i)(2.0f)(std::uint16_t{0})(3.0f)(4.0f)(std::uint16_t{0})(
        std::int16_t(-i))(std::uint8_t(i % 2));
    w.Data(3, p.b);  // 31 bytes: trailing padding omitted
    if (i % 2 == 0) {
      Pack q;
      q(std::uint64_t(5000000 + 10000 * i + 1))(10.0f)(20.0f)(std::uint16_t{0})(30.0f)(40.0f)(std::uint16_t{0})(
          std::int16_t(7))(std::uint8_t(1))
          .Pad(3);
      w.Data(4, q.b);  // full 34 bytes
    }
    if (i == 4) {
      w.Sync();
      w.ParamF("MC_ROLL_P", 7.0f);
      w.Text('6', 5040000, "hello");
      w.Text('4', 5040001, "tagged", 42);
      w.Dropout(25);
    }
  }
  return w;
}

TEST(ULogSynthetic, EveryMessageType) {
  const auto w = Synthetic();
  const auto c = Collect(w.bytes);
  EXPECT_TRUE(c.summary.skipped.empty());
  EXPECT_EQ(c.summary.header.start_time_us, 5000000u);
  ASSERT_EQ(c.info.size(), 3u);
  EXPECT_EQ(c.info[0].text, "HELI!");
  EXPECT_EQ(c.info[1].number, double(0x010c0300));
  EXPECT_EQ(c.info[2].text, "part one part two");
  ASSERT_EQ(c.parameters.size(), 3u);
  EXPECT_EQ(c.parameters[0].first.number, 6.5);
  EXPECT_EQ(c.parameters[0].second, 0u);
  EXPECT_EQ(c.parameters[1].first.number, 1.0);
  EXPECT_EQ(c.parameters[2].first.number, 7.0);
  EXPECT_EQ(c.parameters[2].second, 5000000u + 40001u);  // time of the last data message before it (instance 1)
  ASSERT_EQ(c.default_parameters.size(), 1u);
  EXPECT_EQ(c.default_parameters[0].second, 2);
  ASSERT_EQ(c.texts.size(), 2u);
  EXPECT_EQ(c.texts[0].text, "hello");
  EXPECT_FALSE(c.texts[0].tag.has_value());
  EXPECT_EQ(*c.texts[1].tag, 42);
  EXPECT_EQ(c.texts[1].timestamp_us, 5040001u);
  ASSERT_EQ(c.dropouts.size(), 1u);
  EXPECT_EQ(c.dropouts[0].first, 25);
  EXPECT_EQ(c.summary.syncs, 1u);

  const auto* d0 = c.Find("demo", 0);
  const auto* d1 = c.Find("demo", 1);
  ASSERT_TRUE(d0 && d1);
  EXPECT_EQ(d0->rows(), 10u);
  EXPECT_EQ(d1->rows(), 5u);
  const std::vector<std::string> names = {"timestamp",  "p[0].xy[0]", "p[0].xy[1]", "p[1].xy[0]",
                                          "p[1].xy[1]", "k",          "ok"};
  EXPECT_EQ(d0->fields, names);
  EXPECT_EQ(d0->at(7, 1), 7.0);
  EXPECT_EQ(d0->at(7, 4), 4.0);
  EXPECT_EQ(d0->at(7, 5), -7.0);
  EXPECT_EQ(d0->at(7, 6), 1.0);
  EXPECT_EQ(d1->at(2, 3), 30.0);
  EXPECT_EQ(d1->timestamp_us[2], 5040001u);
  const auto* t = Topic(c, "demo", 0);
  EXPECT_EQ(t->sub.format->size, 34u);      // 8 + 2 * (8 + 2) + 2 + 1 + 3
  EXPECT_EQ(t->sub.format->min_size, 31u);  // without the trailing uint8_t[3] _padding0
}

TEST(ULogSynthetic, AppendedDataIsReadAfterItsOffset) {
  ULogWriter w(0, false);
  // flags with appended-data bit; the offset is patched below
  std::vector<std::uint8_t> flags(40, 0);
  flags[8] = 1;
  w.Msg('B', flags);
  const std::size_t offs_at = 16 + 3 + 16;
  w.Format("t:uint64_t timestamp;float x;");
  w.Subscribe(0, 1, "t");
  w.Data(1, Pack()(std::uint64_t{1})(1.0f).b);
  // a message cut by the end of the regular log (as after a crash), then appended data
  const std::size_t cut_at = w.bytes.size();
  w.Data(1, Pack()(std::uint64_t{2})(2.0f).b);
  w.bytes.resize(cut_at + 5);
  const std::uint64_t appended = w.bytes.size();
  std::memcpy(w.bytes.data() + offs_at, &appended, 8);
  w.Data(1, Pack()(std::uint64_t{3})(3.0f).b);
  const auto c = Collect(w.bytes);
  ASSERT_EQ(c.summary.header.appended_offsets[0], appended);
  const auto* s = c.Find("t");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->rows(), 2u);
  EXPECT_EQ(s->timestamp_us[1], 3u);
  ASSERT_EQ(c.summary.skipped.size(), 1u);
  EXPECT_EQ(c.summary.skipped[0].offset, cut_at);
  EXPECT_NE(c.summary.skipped[0].reason.find("appended"), std::string::npos);
}

TEST(ULogCorrupt, UnknownIncompatFlagIsRefused) {
  ULogWriter w(0, true, 0x02);
  w.Format("t:uint64_t timestamp;");
  EXPECT_THROW(Collect(w.bytes), ulog::UnsupportedLogError);
  ULogWriter w2(0, false);
  std::vector<std::uint8_t> flags(40, 0);
  flags[8 + 5] = 0x10;  // incompat[5]
  w2.Msg('B', flags);
  try {
    Collect(w2.bytes);
    FAIL() << "no exception";
  } catch (const ulog::UnsupportedLogError& e) {
    EXPECT_NE(std::string(e.what()).find("incompat[5]"), std::string::npos) << e.what();
  }
}

TEST(ULogCorrupt, CutAtEveryOffsetNeverCrashes) {
  const auto full = Synthetic().bytes;
  const auto ref = Collect(full);
  for (std::size_t n = 0; n <= full.size(); ++n) {
    std::vector<std::uint8_t> b(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      const auto c = Collect(b);
      EXPECT_LE(c.summary.data_messages, ref.summary.data_messages);
      if (n < full.size()) {
        // anything but a cut at a message boundary is reported
        std::uint64_t covered = c.summary.bytes;
        EXPECT_EQ(covered, n);
      }
    } catch (const LogFormatError&) {
      EXPECT_LT(n, 200u) << "only a cut inside the definitions may leave nothing usable";
    }
  }
}

TEST(ULogCorrupt, CutRealLogAtManyOffsets) {
  const std::string path = FixtureDir() + "/px4/sample_log_small.ulg";
  const auto full = Slurp(path);
  std::uint64_t prev = 0;
  for (std::size_t n = 100000; n < full.size(); n += 37111) {
    const auto c =
        Collect(std::vector<std::uint8_t>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n)), false);
    EXPECT_GE(c.summary.data_messages, prev);
    prev = c.summary.data_messages;
    EXPECT_LE(c.summary.skipped.size(), 1u);
  }
  EXPECT_GT(prev, 14000u);
}

TEST(ULogCorrupt, ZeroedBlockIsSkippedAndReadingResumesAtSync) {
  const std::string path = FixtureDir() + "/rflymad-hil/TestCase_1_cut.ulg";
  auto b = Slurp(path);
  const std::size_t at = 400000;
  std::fill(b.begin() + at, b.begin() + at + 4096, 0);
  const auto c = Collect(b, false);
  ASSERT_GE(c.summary.skipped.size(), 1u);
  const auto& s = c.summary.skipped.front();
  EXPECT_LE(s.offset, at + 4096);   // a message straddling the block start may still be valid
  EXPECT_GE(s.offset + 70000, at);  // ... but no message starts more than 64 kB before it
  EXPECT_GE(s.offset + s.bytes, at + 4096);
  EXPECT_LT(s.bytes, 200000u);  // syncs are about 50 kB apart
  EXPECT_NE(s.reason.find("sync"), std::string::npos) << s.reason;
  EXPECT_LT(c.summary.data_messages, 9504u);
  EXPECT_GT(c.summary.data_messages, 8000u);
}

TEST(ULogCorrupt, BadSizeAndNonLetterTypeResync) {
  auto w = Synthetic();
  auto b = w.bytes;
  // find the 3rd data message of msg_id 3 and corrupt its size field
  std::size_t pos = 16, seen = 0, target = 0;
  while (pos + 3 <= b.size()) {
    const std::size_t sz = b[pos] | (b[pos + 1] << 8);
    if (b[pos + 2] == 'D' && b[pos + 3] == 3 && ++seen == 3) target = pos;
    pos += 3 + sz;
  }
  ASSERT_GT(target, 0u);
  auto bad = b;
  bad[target] = 20;  // 20 bytes instead of 37
  const auto c = Collect(bad);
  ASSERT_FALSE(c.summary.skipped.empty());
  EXPECT_EQ(c.summary.skipped[0].offset, target);
  EXPECT_NE(c.summary.skipped[0].reason.find("payload bytes"), std::string::npos) << c.summary.skipped[0].reason;
  EXPECT_NE(c.summary.skipped[0].reason.find("resumed after the sync"), std::string::npos);
  EXPECT_GT(c.Find("demo")->rows(), 5u);  // data after the sync are back
  auto bad2 = b;
  bad2[target + 2] = 0x07;  // non-letter type
  const auto c2 = Collect(bad2);
  ASSERT_FALSE(c2.summary.skipped.empty());
  EXPECT_NE(c2.summary.skipped[0].reason.find("invalid message type 0x7"), std::string::npos)
      << c2.summary.skipped[0].reason;
}

TEST(ULogCorrupt, UnknownLetterTypeIsSkippedByItsSize) {
  ULogWriter w(0);
  w.Format("t:uint64_t timestamp;float x;");
  w.Subscribe(0, 1, "t");
  w.Data(1, Pack()(std::uint64_t{1})(1.0f).b);
  w.Msg('Z', {1, 2, 3, 4, 5});
  w.Data(1, Pack()(std::uint64_t{2})(2.0f).b);
  const auto c = Collect(w.bytes);
  EXPECT_EQ(c.Find("t")->rows(), 2u);
  ASSERT_EQ(c.summary.skipped.size(), 1u);
  EXPECT_EQ(c.summary.skipped[0].bytes, 8u);
  EXPECT_NE(c.summary.skipped[0].reason.find("unknown message type 'Z'"), std::string::npos);
}

TEST(ULogCorrupt, FormatNamingUnknownTypeSkipsOnlyThatTopic) {
  ULogWriter w(0);
  w.Format("good:uint64_t timestamp;float x;");
  w.Format("bad:uint64_t timestamp;mystery_t m;");
  w.Format("loop:uint64_t timestamp;loop inner;");
  w.Subscribe(0, 1, "good");
  w.Subscribe(0, 2, "bad");
  w.Subscribe(0, 3, "loop");
  for (int i = 0; i < 3; ++i) {
    w.Data(1, Pack()(std::uint64_t(i))(1.0f).b);
    w.Data(2, Pack()(std::uint64_t(i))(std::uint32_t{0}).b);
    w.Data(3, Pack()(std::uint64_t(i)).b);
  }
  const auto c = Collect(w.bytes);
  EXPECT_EQ(c.Find("good")->rows(), 3u);
  EXPECT_EQ(c.Find("bad"), nullptr);
  std::string all;
  for (const auto& s : c.summary.skipped) all += s.reason + "\n";
  EXPECT_NE(all.find("names unknown type 'mystery_t'"), std::string::npos) << all;
  EXPECT_NE(all.find("3 data message(s) of topic 'bad'"), std::string::npos) << all;
  EXPECT_NE(all.find("nesting"), std::string::npos) << all;
}

TEST(ULogCorrupt, BadMagicIsReportedAndReadingContinues) {
  auto b = Synthetic().bytes;
  b[0] = 'X';
  const auto c = Collect(b);
  EXPECT_FALSE(c.summary.header.magic_ok);
  ASSERT_FALSE(c.summary.skipped.empty());
  EXPECT_EQ(c.summary.skipped[0].offset, 0u);
  EXPECT_NE(c.summary.skipped[0].reason.find("magic"), std::string::npos);
  EXPECT_EQ(c.Find("demo")->rows(), 10u);
}

TEST(ULogCorrupt, NotAULogThrowsNamingTheFile) {
  const std::string text = "t,gyro_x\n0,1\n0.01,2\n0.02,3\n";
  const std::vector<std::uint8_t> b(text.begin(), text.end());
  try {
    Collect(b);
    FAIL() << "no exception";
  } catch (const LogFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("test.ulg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos) << e.what();
  }
  const std::vector<std::uint8_t> tiny = {0x55, 0x4C};
  EXPECT_THROW(Collect(tiny), LogFormatError);
  EXPECT_THROW(ulog::CollectULogTopics("/nonexistent/x.ulg", nullptr), LogFormatError);
}

TEST(ULogCorrupt, DataForUnknownMsgIdResyncs) {
  ULogWriter w(0);
  w.Format("t:uint64_t timestamp;float x;");
  w.Subscribe(0, 1, "t");
  w.Data(1, Pack()(std::uint64_t{1})(1.0f).b);
  w.Data(9, Pack()(std::uint64_t{2})(2.0f).b);
  w.Data(1, Pack()(std::uint64_t{3})(3.0f).b);
  w.Sync();
  w.Data(1, Pack()(std::uint64_t{4})(4.0f).b);
  const auto c = Collect(w.bytes);
  ASSERT_EQ(c.Find("t")->rows(), 2u);
  EXPECT_EQ(c.Find("t")->timestamp_us[1], 4u);
  ASSERT_EQ(c.summary.skipped.size(), 1u);
  EXPECT_NE(c.summary.skipped[0].reason.find("unknown msg_id 9"), std::string::npos);
}

TEST(ULogCorrupt, RandomBytesNeverCrash) {
  auto base = Synthetic().bytes;
  std::uint64_t s = 12345;
  for (int trial = 0; trial < 300; ++trial) {
    auto b = base;
    for (int k = 0; k < 4; ++k) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      b[16 + (s >> 33) % (b.size() - 16)] = static_cast<std::uint8_t>(s >> 20);
    }
    try {
      const auto c = Collect(b);
      EXPECT_LE(c.summary.bytes, b.size());
    } catch (const LogFormatError&) {
    }
  }
}

}  // namespace
}  // namespace helisim::logs
