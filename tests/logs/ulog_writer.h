#pragma once
// Test helper: writes ULog bytes (header, flags, formats, info, parameters, subscriptions, data, text,
// sync, dropouts) so that tests can build small logs with known contents in memory.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace helisim::logs::test_util {

class ULogWriter {
 public:
  std::vector<std::uint8_t> bytes;

  /// Header: magic, version, start time (us).
  explicit ULogWriter(std::uint64_t start_us = 1000000, bool flags = true, std::uint8_t incompat0 = 0,
                      std::uint64_t appended0 = 0) {
    const std::uint8_t magic[7] = {0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35};
    bytes.assign(magic, magic + 7);
    bytes.push_back(1);
    Put(start_us);
    if (flags) {
      std::vector<std::uint8_t> p(40, 0);
      p[8] = incompat0;
      std::memcpy(p.data() + 16, &appended0, 8);
      Msg('B', p);
    }
  }
  template <typename T>
  void Put(T v, std::vector<std::uint8_t>* dst = nullptr) {
    std::vector<std::uint8_t>& d = dst ? *dst : bytes;
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    d.insert(d.end(), p, p + sizeof(T));
  }
  void Msg(char type, const std::vector<std::uint8_t>& payload) {
    Put(static_cast<std::uint16_t>(payload.size()));
    bytes.push_back(static_cast<std::uint8_t>(type));
    bytes.insert(bytes.end(), payload.begin(), payload.end());
  }
  static std::vector<std::uint8_t> Str(const std::string& s) { return {s.begin(), s.end()}; }
  void Format(const std::string& def) { Msg('F', Str(def)); }
  void Info(const std::string& key, const std::vector<std::uint8_t>& value) {
    std::vector<std::uint8_t> p{static_cast<std::uint8_t>(key.size())};
    p.insert(p.end(), key.begin(), key.end());
    p.insert(p.end(), value.begin(), value.end());
    Msg('I', p);
  }
  void MultiInfo(const std::string& key, const std::string& value, bool continued) {
    std::vector<std::uint8_t> p{static_cast<std::uint8_t>(continued), static_cast<std::uint8_t>(key.size())};
    p.insert(p.end(), key.begin(), key.end());
    p.insert(p.end(), value.begin(), value.end());
    Msg('M', p);
  }
  void ParamF(const std::string& name, float v, char type = 'P', std::uint8_t default_types = 1) {
    const std::string key = "float " + name;
    std::vector<std::uint8_t> p;
    if (type == 'Q') p.push_back(default_types);
    p.push_back(static_cast<std::uint8_t>(key.size()));
    p.insert(p.end(), key.begin(), key.end());
    Put(v, &p);
    Msg(type, p);
  }
  void ParamI(const std::string& name, std::int32_t v) {
    const std::string key = "int32_t " + name;
    std::vector<std::uint8_t> p{static_cast<std::uint8_t>(key.size())};
    p.insert(p.end(), key.begin(), key.end());
    Put(v, &p);
    Msg('P', p);
  }
  void Subscribe(std::uint8_t multi, std::uint16_t id, const std::string& topic) {
    std::vector<std::uint8_t> p{multi};
    Put(id, &p);
    p.insert(p.end(), topic.begin(), topic.end());
    Msg('A', p);
  }
  /// Data message: msg_id then the given payload bytes.
  void Data(std::uint16_t id, const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> p;
    Put(id, &p);
    p.insert(p.end(), payload.begin(), payload.end());
    Msg('D', p);
  }
  void Text(std::uint8_t level, std::uint64_t ts, const std::string& text, int tag = -1) {
    std::vector<std::uint8_t> p{level};
    if (tag >= 0) Put(static_cast<std::uint16_t>(tag), &p);
    Put(ts, &p);
    p.insert(p.end(), text.begin(), text.end());
    Msg(tag >= 0 ? 'C' : 'L', p);
  }
  void Sync() { Msg('S', {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12}); }
  void Dropout(std::uint16_t ms) {
    std::vector<std::uint8_t> p;
    Put(ms, &p);
    Msg('O', p);
  }
};

/// Little-endian packing of a sequence of values into payload bytes.
class Pack {
 public:
  template <typename T>
  Pack& operator()(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
    return *this;
  }
  Pack& Pad(std::size_t n) {
    b.insert(b.end(), n, 0);
    return *this;
  }
  std::vector<std::uint8_t> b;
};

}  // namespace helisim::logs::test_util
