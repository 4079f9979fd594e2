// ULog reader: see ulog.h. Every access to the input goes through Window::Ensure() and explicit length
// checks; values are copied out with memcpy (fields are unaligned).
#include "logs/ulog.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/format.h"

namespace helisim::logs::ulog {
namespace {

constexpr std::uint8_t kMagic[7] = {0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35};
constexpr std::uint8_t kSync[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kMsgHeader = 3;
constexpr int kMaxNesting = 16;

template <typename T>
T Load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// One value of base type t at p (little-endian, unaligned) as a double; bool as 0/1, char as int8.
double LoadAs(BaseType t, const std::uint8_t* p) {
  switch (t) {
    case BaseType::kInt8:
      return Load<std::int8_t>(p);
    case BaseType::kUInt8:
      return Load<std::uint8_t>(p);
    case BaseType::kInt16:
      return Load<std::int16_t>(p);
    case BaseType::kUInt16:
      return Load<std::uint16_t>(p);
    case BaseType::kInt32:
      return Load<std::int32_t>(p);
    case BaseType::kUInt32:
      return Load<std::uint32_t>(p);
    case BaseType::kInt64:
      return static_cast<double>(Load<std::int64_t>(p));
    case BaseType::kUInt64:
      return static_cast<double>(Load<std::uint64_t>(p));
    case BaseType::kFloat:
      return Load<float>(p);
    case BaseType::kDouble:
      return Load<double>(p);
    case BaseType::kBool:
      return Load<std::uint8_t>(p) != 0 ? 1.0 : 0.0;
    case BaseType::kChar:
      return Load<std::int8_t>(p);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string Hex(std::uint64_t v) {
  std::ostringstream o;
  o << "0x" << std::hex << v;
  return o.str();
}

std::string Printable(std::uint8_t c) {
  if (c >= 0x20 && c < 0x7F) return std::string("'") + static_cast<char>(c) + "'";
  return Hex(c);
}

bool IsLetter(std::uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

// Byte source: an istream or a memory block.
class Source {
 public:
  virtual ~Source() = default;
  virtual std::size_t Read(std::uint8_t* dst, std::size_t n) = 0;
};

class StreamSource : public Source {
 public:
  explicit StreamSource(std::istream& in) : in_(in) {}
  std::size_t Read(std::uint8_t* dst, std::size_t n) override {
    in_.read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount());
  }

 private:
  std::istream& in_;
};

class MemorySource : public Source {
 public:
  MemorySource(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  std::size_t Read(std::uint8_t* dst, std::size_t n) override {
    const std::size_t k = std::min(n, n_ - at_);
    if (k > 0) std::memcpy(dst, d_ + at_, k);
    at_ += k;
    return k;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t at_ = 0;
};

// A sliding window over the source: [off_, off_ + len_) of the file is in buf_.
class Window {
 public:
  explicit Window(Source& s) : src_(s), buf_(1u << 17) {}
  // Makes up to n bytes from file offset `pos` available; returns how many are (less only at EOF).
  std::size_t Ensure(std::uint64_t pos, std::size_t n) {
    if (pos < off_) return 0;  // never happens: the parser only moves forward
    if (pos + n > off_ + len_ && !eof_) {
      // drop everything before pos
      if (pos >= off_ + len_) {
        std::uint64_t skip = pos - (off_ + len_);
        off_ += len_;
        len_ = 0;
        while (skip > 0 && !eof_) {
          const std::size_t k =
              src_.Read(buf_.data(), static_cast<std::size_t>(std::min<std::uint64_t>(skip, buf_.size())));
          if (k == 0) eof_ = true;
          skip -= k;
          off_ += k;
        }
      } else {
        const std::size_t keep = static_cast<std::size_t>(off_ + len_ - pos);
        std::memmove(buf_.data(), buf_.data() + (pos - off_), keep);
        off_ = pos;
        len_ = keep;
      }
      if (n > buf_.size()) buf_.resize(n);
      while (len_ < buf_.size() && !eof_) {
        const std::size_t k = src_.Read(buf_.data() + len_, buf_.size() - len_);
        if (k == 0) eof_ = true;
        len_ += k;
      }
    }
    if (pos >= off_ + len_) return 0;
    return static_cast<std::size_t>(std::min<std::uint64_t>(n, off_ + len_ - pos));
  }
  const std::uint8_t* At(std::uint64_t pos) const { return buf_.data() + (pos - off_); }

 private:
  Source& src_;
  std::vector<std::uint8_t> buf_;
  std::uint64_t off_ = 0;
  std::size_t len_ = 0;
  bool eof_ = false;
};

// Decodes a "type name" key with a value of `n` bytes.
bool DecodeValue(const std::string& key, const std::uint8_t* p, std::size_t n, Value& out, std::string& err) {
  const std::size_t sp = key.find(' ');
  if (sp == std::string::npos || sp == 0 || sp + 1 >= key.size()) {
    err = "key '" + key + "' is not 'type name'";
    return false;
  }
  out.type = key.substr(0, sp);
  out.key = key.substr(sp + 1);
  std::string base = out.type;
  std::size_t count = 1;
  const std::size_t br = base.find('[');
  if (br != std::string::npos) {
    const std::string num = base.substr(br + 1, base.size() >= br + 2 ? base.size() - br - 2 : 0);
    base = base.substr(0, br);
    count = 0;
    for (char c : num) {
      if (c < '0' || c > '9' || count > 1000000) {
        err = "bad array size in type '" + out.type + "'";
        return false;
      }
      count = count * 10 + static_cast<std::size_t>(c - '0');
    }
  }
  if (base == "char") {
    out.is_string = true;
    std::size_t len = n;
    const void* z = std::memchr(p, 0, n);
    if (z) len = static_cast<std::size_t>(static_cast<const std::uint8_t*>(z) - p);
    out.text.assign(reinterpret_cast<const char*>(p), len);
    return true;
  }
  const auto bt = ParseBaseType(base);
  if (!bt) {
    std::ostringstream o;
    o << "<" << n << " bytes of " << out.type << ">";
    out.text = o.str();
    out.number = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const std::size_t es = BaseTypeSize(*bt);
  const std::size_t have = std::min(count, n / es);
  out.text.clear();
  for (std::size_t i = 0; i < have; ++i) {
    const double x = LoadAs(*bt, p + i * es);
    if (i == 0) out.number = x;
    out.text += (i ? "," : "") + common::FormatSignificant(x, 9);
  }
  if (have == 0) out.number = std::numeric_limits<double>::quiet_NaN();
  return true;
}

class Parser {
 public:
  Parser(Source& src, std::string origin, ULogVisitor& v) : win_(src), vis_(v) { sum_.origin = std::move(origin); }

  ReadSummary Run() {
    ReadHeader();
    while (true) {
      const std::size_t avail = win_.Ensure(pos_, kMsgHeader);
      if (avail == 0) break;
      if (avail < kMsgHeader) {
        Skip(pos_, avail, "truncated message header at the end of the file");
        pos_ += avail;
        break;
      }
      if (NextBoundary() && pos_ + kMsgHeader > *NextBoundary()) {
        JumpToBoundary("message header cut by the appended-data offset");
        continue;
      }
      const std::uint8_t* h = win_.At(pos_);
      const std::size_t size = Load<std::uint16_t>(h);
      const std::uint8_t type = h[2];
      if (!IsLetter(type)) {
        Corrupt("invalid message type " + Printable(type) + " (size " + std::to_string(size) + ")");
        continue;
      }
      if (size == 0) {
        Corrupt("message of type " + Printable(type) + " with size 0");
        continue;
      }
      const std::size_t got = win_.Ensure(pos_, kMsgHeader + size);
      if (got < kMsgHeader + size) {
        Skip(pos_, got,
             "truncated message of type " + Printable(type) + " at the end of the file (needs " +
                 std::to_string(kMsgHeader + size) + " bytes, " + std::to_string(got) + " left)");
        pos_ += got;
        break;
      }
      if (NextBoundary() && pos_ + kMsgHeader + size > *NextBoundary()) {
        JumpToBoundary("message of type " + Printable(type) + " cut by the appended-data offset");
        continue;
      }
      const std::uint8_t* p = win_.At(pos_) + kMsgHeader;
      std::string err;
      const Outcome oc = Handle(type, p, size, err);
      if (oc == Outcome::kOk) {
        ++sum_.messages;
        pos_ += kMsgHeader + size;
      } else if (oc == Outcome::kSkip) {
        Skip(pos_, kMsgHeader + size, err);
        pos_ += kMsgHeader + size;
      } else {
        Corrupt(err);
      }
    }
    EmitHeader();
    for (const auto& [id, o] : orphans_) {
      SkippedRegion r{o.first_offset, o.bytes,
                      std::to_string(o.count) + " data message(s) of " + o.what + " skipped: " + o.reason};
      AddSkipped(r);
    }
    std::stable_sort(sum_.skipped.begin(), sum_.skipped.end(),
                     [](const SkippedRegion& a, const SkippedRegion& b) { return a.offset < b.offset; });
    sum_.bytes = pos_;
    if (sum_.messages == 0 || (!sum_.header.magic_ok && sum_.data_messages == 0)) {
      std::string what = sum_.origin + ": not a usable ULog (" +
                         (sum_.header.magic_ok ? std::string("no valid message after the header")
                                               : std::string("bad magic and no data message recovered")) +
                         ")";
      for (std::size_t i = 0; i < sum_.skipped.size() && i < 5; ++i)
        what += "; skipped " + std::to_string(sum_.skipped[i].bytes) + " bytes at offset " +
                std::to_string(sum_.skipped[i].offset) + ": " + sum_.skipped[i].reason;
      throw LogFormatError(what);
    }
    return sum_;
  }

 private:
  enum class Outcome { kOk, kSkip, kCorrupt };

  struct Orphan {
    std::uint64_t first_offset = 0, bytes = 0, count = 0;
    std::string what, reason;
  };

  void ReadHeader() {
    const std::size_t n = win_.Ensure(0, kHeaderSize);
    if (n < kHeaderSize)
      throw LogFormatError(sum_.origin + ": " + std::to_string(n) + " bytes, shorter than the 16-byte ULog header");
    const std::uint8_t* h = win_.At(0);
    sum_.header.magic_ok = std::memcmp(h, kMagic, sizeof kMagic) == 0;
    sum_.header.version = h[7];
    sum_.header.start_time_us = Load<std::uint64_t>(h + 8);
    pos_ = kHeaderSize;
    if (!sum_.header.magic_ok) {
      Skip(0, kHeaderSize, "bad ULog magic in the file header");
      // the header has a fixed size: if a plausible definition message follows, keep reading there
      const std::size_t a = win_.Ensure(pos_, kMsgHeader);
      const bool plausible = a == kMsgHeader && std::strchr("BFIMPQ", win_.At(pos_)[2]) != nullptr &&
                             win_.At(pos_)[2] != 0 && Load<std::uint16_t>(win_.At(pos_)) > 0;
      if (!plausible) Resync(pos_, "no message after the bad header");
    }
  }

  std::optional<std::uint64_t> NextBoundary() const {
    for (std::uint64_t b : boundaries_)
      if (b >= pos_) return b;
    return std::nullopt;
  }

  void JumpToBoundary(const std::string& reason) {
    const std::uint64_t b = *NextBoundary();
    Skip(pos_, b - pos_, reason);
    pos_ = b;
    boundaries_.erase(std::remove(boundaries_.begin(), boundaries_.end(), b), boundaries_.end());
  }

  void AddSkipped(const SkippedRegion& r) {
    if (!sum_.skipped.empty()) {
      SkippedRegion& l = sum_.skipped.back();
      if (l.reason == r.reason && l.offset + l.bytes == r.offset) {
        l.bytes += r.bytes;
        return;
      }
    }
    sum_.skipped.push_back(r);
    vis_.OnSkipped(r);
  }

  void Skip(std::uint64_t off, std::uint64_t bytes, const std::string& reason) {
    if (bytes == 0) return;
    AddSkipped({off, bytes, reason});
  }

  void Corrupt(const std::string& reason) { Resync(pos_ + 1, reason, pos_); }

  // Searches for the sync marker from `from`, records [start, after the marker) as skipped.
  void Resync(std::uint64_t from, const std::string& reason, std::optional<std::uint64_t> start = std::nullopt) {
    const std::uint64_t s = start.value_or(from);
    std::uint64_t at = from;
    while (true) {
      const std::size_t chunk = 1u << 16;
      const std::size_t n = win_.Ensure(at, chunk);
      if (n < sizeof kSync) {
        Skip(s, at + n - s, reason + " (no sync marker after it)");
        pos_ = at + n;
        return;
      }
      const std::uint8_t* b = win_.At(at);
      for (std::size_t i = 0; i + sizeof kSync <= n; ++i) {
        if (b[i] == kSync[0] && std::memcmp(b + i, kSync, sizeof kSync) == 0) {
          const std::uint64_t m = at + i;
          Skip(s, m + sizeof kSync - s,
               reason + " (resumed after the sync marker at offset " + std::to_string(m) + ")");
          pos_ = m + sizeof kSync;
          ++sum_.syncs;
          vis_.OnSync(m);
          return;
        }
      }
      at += n - (sizeof kSync - 1);
    }
  }

  void EmitHeader() {
    if (header_emitted_) return;
    header_emitted_ = true;
    vis_.OnHeader(sum_.header);
  }

  Outcome Handle(std::uint8_t type, const std::uint8_t* p, std::size_t n, std::string& err) {
    switch (type) {
      case 'B': {
        if (n < 40) return Fail(err, "flag bits message of " + std::to_string(n) + " bytes (needs 40)");
        if (sum_.header.has_flags || header_emitted_) return Fail(err, "second or late flag bits message");
        Header& h = sum_.header;
        h.has_flags = true;
        std::memcpy(h.compat_flags.data(), p, 8);
        std::memcpy(h.incompat_flags.data(), p + 8, 8);
        for (int i = 0; i < 3; ++i) h.appended_offsets[i] = Load<std::uint64_t>(p + 16 + 8 * i);
        // known incompat bits: incompat[0] bit 0 (appended data)
        for (int i = 0; i < 8; ++i) {
          const std::uint8_t unknown = static_cast<std::uint8_t>(h.incompat_flags[i] & (i == 0 ? 0xFE : 0xFF));
          if (unknown)
            throw UnsupportedLogError(sum_.origin + ": unknown incompatible flag bits " + Hex(unknown) +
                                      " in incompat[" + std::to_string(i) + "] of the flag bits message at offset " +
                                      std::to_string(pos_) + "; this reader cannot read the log");
        }
        if (h.incompat_flags[0] & 1)
          for (std::uint64_t o : h.appended_offsets)
            if (o > pos_) boundaries_.push_back(o);
        std::sort(boundaries_.begin(), boundaries_.end());
        EmitHeader();
        return Outcome::kOk;
      }
      case 'F': {
        EmitHeader();
        const std::string s(reinterpret_cast<const char*>(p), n);
        const std::size_t c = s.find(':');
        if (c == std::string::npos || c == 0) return Fail(err, "format definition without 'name:'");
        const std::string name = s.substr(0, c);
        std::string def = s.substr(c + 1);
        while (!def.empty() && def.back() == '\0') def.pop_back();
        raw_formats_[name] = def;
        resolved_.clear();  // a redefinition may change what depends on it
        vis_.OnFormatText(name, def);
        return Outcome::kOk;
      }
      case 'I':
      case 'P': {
        EmitHeader();
        if (n < 1) return Fail(err, "empty info message");
        const std::size_t kl = p[0];
        if (kl == 0 || 1 + kl > n)
          return Fail(err, "info/parameter key length " + std::to_string(kl) + " exceeds the message");
        Value v;
        if (!DecodeValue(std::string(reinterpret_cast<const char*>(p + 1), kl), p + 1 + kl, n - 1 - kl, v, err))
          return Outcome::kCorrupt;
        if (type == 'I')
          vis_.OnInfo(v, false, false);
        else
          vis_.OnParameter(v,
                           in_data_ ? std::max<std::uint64_t>(last_ts_ ? last_ts_ : sum_.header.start_time_us, 1) : 0);
        return Outcome::kOk;
      }
      case 'M': {
        EmitHeader();
        if (n < 2) return Fail(err, "multi-info message too short");
        const bool cont = p[0] != 0;
        const std::size_t kl = p[1];
        if (kl == 0 || 2 + kl > n) return Fail(err, "multi-info key length exceeds the message");
        Value v;
        if (!DecodeValue(std::string(reinterpret_cast<const char*>(p + 2), kl), p + 2 + kl, n - 2 - kl, v, err))
          return Outcome::kCorrupt;
        vis_.OnInfo(v, true, cont);
        return Outcome::kOk;
      }
      case 'Q': {
        EmitHeader();
        if (n < 2) return Fail(err, "default parameter message too short");
        const std::uint8_t dt = p[0];
        const std::size_t kl = p[1];
        if (kl == 0 || 2 + kl > n) return Fail(err, "default parameter key length exceeds the message");
        Value v;
        if (!DecodeValue(std::string(reinterpret_cast<const char*>(p + 2), kl), p + 2 + kl, n - 2 - kl, v, err))
          return Outcome::kCorrupt;
        vis_.OnDefaultParameter(v, dt);
        return Outcome::kOk;
      }
      case 'A': {
        EmitHeader();
        in_data_ = true;
        if (n < 4) return Fail(err, "subscription message too short");
        Subscription s;
        s.multi_id = p[0];
        s.msg_id = Load<std::uint16_t>(p + 1);
        s.topic.assign(reinterpret_cast<const char*>(p + 3), n - 3);
        while (!s.topic.empty() && s.topic.back() == '\0') s.topic.pop_back();
        if (s.topic.empty()) return Fail(err, "subscription without a topic name");
        std::string ferr;
        s.format = Resolve(s.topic, 0, ferr);
        invalid_.erase(s.msg_id);
        if (!s.format) {
          subs_.erase(s.msg_id);
          invalid_[s.msg_id] = {"topic '" + s.topic + "' (msg_id " + std::to_string(s.msg_id) + ")", ferr};
          err = "subscription to '" + s.topic + "' (msg_id " + std::to_string(s.msg_id) + ") unusable: " + ferr;
          return Outcome::kSkip;
        }
        subs_[s.msg_id] = s;
        vis_.OnSubscription(subs_[s.msg_id]);
        return Outcome::kOk;
      }
      case 'R': {
        if (n != 2) return Fail(err, "unsubscription message of " + std::to_string(n) + " bytes (needs 2)");
        const std::uint16_t id = Load<std::uint16_t>(p);
        subs_.erase(id);
        vis_.OnUnsubscription(id);
        return Outcome::kOk;
      }
      case 'D': {
        EmitHeader();
        in_data_ = true;
        if (n < 2) return Fail(err, "data message too short");
        const std::uint16_t id = Load<std::uint16_t>(p);
        const auto it = subs_.find(id);
        if (it == subs_.end()) {
          const auto inv = invalid_.find(id);
          if (inv != invalid_.end()) {
            Orphan& o = orphans_[id];
            if (o.count == 0) {
              o.first_offset = pos_;
              o.what = inv->second.first;
              o.reason = inv->second.second;
            }
            ++o.count;
            o.bytes += kMsgHeader + n;
            return Outcome::kOk;  // consistent stream; reported once per msg_id at the end
          }
          return Fail(err, "data message for unknown msg_id " + std::to_string(id));
        }
        const Format& f = *it->second.format;
        const std::size_t ps = n - 2;
        if (ps < f.min_size || ps > f.size)
          return Fail(err, "data message of '" + it->second.topic + "' with " + std::to_string(ps) +
                               " payload bytes (format: " + std::to_string(f.min_size) + ".." + std::to_string(f.size) +
                               ")");
        DataView d;
        d.sub = &it->second;
        d.payload = p + 2;
        d.size = ps;
        d.file_offset = pos_;
        if (f.timestamp_offset && *f.timestamp_offset + 8 <= ps)
          d.timestamp_us = Load<std::uint64_t>(d.payload + *f.timestamp_offset);
        last_ts_ = d.timestamp_us;
        ++sum_.data_messages;
        vis_.OnData(d);
        return Outcome::kOk;
      }
      case 'L':
      case 'C': {
        const std::size_t need = type == 'L' ? 9 : 11;
        if (n < need) return Fail(err, "logged text message too short");
        LoggedText t;
        t.level = p[0];
        std::size_t o = 1;
        if (type == 'C') {
          t.tag = Load<std::uint16_t>(p + 1);
          o = 3;
        }
        t.timestamp_us = Load<std::uint64_t>(p + o);
        t.text.assign(reinterpret_cast<const char*>(p + o + 8), n - o - 8);
        ++sum_.text_messages;
        vis_.OnText(t);
        return Outcome::kOk;
      }
      case 'S': {
        if (n != 8 || std::memcmp(p, kSync, 8) != 0) return Fail(err, "sync message with a wrong marker");
        ++sum_.syncs;
        vis_.OnSync(pos_);
        return Outcome::kOk;
      }
      case 'O': {
        if (n != 2) return Fail(err, "dropout message of " + std::to_string(n) + " bytes (needs 2)");
        const std::uint16_t ms = Load<std::uint16_t>(p);
        ++sum_.dropouts;
        sum_.dropout_ms += ms;
        vis_.OnDropout(ms, last_ts_);
        return Outcome::kOk;
      }
      default:
        err = "unknown message type " + Printable(type) + " (" + std::to_string(n) + " bytes) skipped";
        return Outcome::kSkip;
    }
  }

  static Outcome Fail(std::string& err, const std::string& what) {
    err = what;
    return Outcome::kCorrupt;
  }

  // Flattens format `name`; nullptr with `err` on failure.
  std::shared_ptr<const Format> Resolve(const std::string& name, int depth, std::string& err) {
    const auto c = resolved_.find(name);
    if (c != resolved_.end()) {
      if (!c->second) err = failed_[name];
      return c->second;
    }
    if (depth > kMaxNesting) {
      err = "format nesting deeper than " + std::to_string(kMaxNesting) + " (recursive definition?) at '" + name + "'";
      return nullptr;
    }
    const auto raw = raw_formats_.find(name);
    if (raw == raw_formats_.end()) {
      err = "no format named '" + name + "'";
      return nullptr;
    }
    auto f = std::make_shared<Format>();
    f->name = name;
    std::size_t off = 0;
    std::size_t trailing_pad = 0;
    std::stringstream ss(raw->second);
    std::string item;
    while (std::getline(ss, item, ';')) {
      if (item.empty()) continue;
      const std::size_t sp = item.find(' ');
      if (sp == std::string::npos || sp == 0 || sp + 1 >= item.size()) {
        err = "format '" + name + "': field '" + item + "' is not 'type name'";
        return Cache(name, nullptr, err);
      }
      std::string type = item.substr(0, sp);
      const std::string fname = item.substr(sp + 1);
      std::size_t count = 1;
      bool array = false;
      const std::size_t br = type.find('[');
      if (br != std::string::npos) {
        if (type.back() != ']' || br + 2 > type.size() - 1 + 1) {
          err = "format '" + name + "': bad array type '" + type + "'";
          return Cache(name, nullptr, err);
        }
        const std::string num = type.substr(br + 1, type.size() - br - 2);
        if (num.empty() || num.size() > 5) {
          err = "format '" + name + "': bad array size in '" + type + "'";
          return Cache(name, nullptr, err);
        }
        count = 0;
        for (char ch : num) {
          if (ch < '0' || ch > '9') {
            err = "format '" + name + "': bad array size in '" + type + "'";
            return Cache(name, nullptr, err);
          }
          count = count * 10 + static_cast<std::size_t>(ch - '0');
        }
        type = type.substr(0, br);
        array = true;
      }
      const bool padding = fname.rfind("_padding", 0) == 0;
      const auto bt = ParseBaseType(type);
      std::size_t elem = 0;
      std::shared_ptr<const Format> nested;
      if (bt) {
        elem = BaseTypeSize(*bt);
      } else {
        std::string nerr;
        nested = Resolve(type, depth + 1, nerr);
        if (!nested) {
          err = "format '" + name + "': field '" + fname + "' names unknown type '" + type + "' (" + nerr + ")";
          return Cache(name, nullptr, err);
        }
        elem = nested->size;
      }
      if (off + elem * count > 65535) {
        err = "format '" + name + "' is larger than a ULog message can be";
        return Cache(name, nullptr, err);
      }
      if (padding) {
        trailing_pad += elem * count;
      } else {
        trailing_pad = 0;
        for (std::size_t i = 0; i < count; ++i) {
          const std::string base = array ? fname + "[" + std::to_string(i) + "]" : fname;
          const std::size_t eo = off + i * elem;
          if (bt) {
            f->fields.push_back({base, *bt, eo});
          } else {
            for (const Field& nf : nested->fields) f->fields.push_back({base + "." + nf.name, nf.type, eo + nf.offset});
          }
        }
        if (fname == "timestamp" && bt == BaseType::kUInt64 && !array && depth == 0) f->timestamp_offset = off;
      }
      off += elem * count;
    }
    f->size = off;
    f->min_size = off - trailing_pad;
    return Cache(name, f, err);
  }

  std::shared_ptr<const Format> Cache(const std::string& name, std::shared_ptr<const Format> f,
                                      const std::string& err) {
    resolved_[name] = f;
    if (!f) failed_[name] = err;
    return f;
  }

  Window win_;
  ULogVisitor& vis_;
  ReadSummary sum_;
  std::uint64_t pos_ = 0;
  std::uint64_t last_ts_ = 0;
  bool in_data_ = false;
  bool header_emitted_ = false;
  std::vector<std::uint64_t> boundaries_;
  std::map<std::string, std::string> raw_formats_;
  std::map<std::string, std::shared_ptr<const Format>> resolved_;
  std::map<std::string, std::string> failed_;
  std::map<std::uint16_t, Subscription> subs_;
  std::map<std::uint16_t, std::pair<std::string, std::string>> invalid_;  // msg_id -> (what, why)
  std::map<std::uint16_t, Orphan> orphans_;
};

class CollectVisitor : public ULogVisitor {
 public:
  CollectVisitor(ULogContents& c, const std::function<bool(const std::string&, std::uint8_t)>& keep)
      : c_(c), keep_(keep) {}
  void OnInfo(const Value& v, bool multi, bool continued) override {
    if (multi && continued) {
      for (auto it = c_.info.rbegin(); it != c_.info.rend(); ++it)
        if (it->key == v.key) {
          it->text += v.text;
          return;
        }
    }
    c_.info.push_back(v);
  }
  void OnParameter(const Value& v, std::uint64_t t) override { c_.parameters.emplace_back(v, t); }
  void OnDefaultParameter(const Value& v, std::uint8_t d) override { c_.default_parameters.emplace_back(v, d); }
  void OnSubscription(const Subscription& s) override {
    const auto old = index_.find(s.msg_id);
    if (old == index_.end() || c_.topics[old->second].sub.topic != s.topic ||
        c_.topics[old->second].sub.multi_id != s.multi_id) {
      c_.topics.push_back({s, 0, 0, 0, 0, 0});
      index_[s.msg_id] = c_.topics.size() - 1;
    }
    const bool k = keep_ && keep_(s.topic, s.multi_id);
    if (k) {
      TopicSeries& ts = c_.series[{s.topic, s.multi_id}];
      ts.topic = s.topic;
      ts.multi_id = s.multi_id;
      if (ts.fields.empty())
        for (const Field& f : s.format->fields) ts.fields.push_back(f.name);
      keep_id_[s.msg_id] = &ts;
    } else {
      keep_id_.erase(s.msg_id);
    }
  }
  void OnData(const DataView& d) override {
    auto ii = index_.find(d.sub->msg_id);
    if (ii != index_.end()) {
      auto& ti = c_.topics[ii->second];
      if (ti.count == 0) ti.first_us = ti.min_us = ti.max_us = d.timestamp_us;
      ti.last_us = d.timestamp_us;
      ti.min_us = std::min(ti.min_us, d.timestamp_us);
      ti.max_us = std::max(ti.max_us, d.timestamp_us);
      if (d.timestamp_us == 0) {
        ++ti.zero_stamped;
      } else {
        ti.min_stamped_us = ti.min_stamped_us == 0 ? d.timestamp_us : std::min(ti.min_stamped_us, d.timestamp_us);
      }
      ++ti.count;
    }
    auto k = keep_id_.find(d.sub->msg_id);
    if (k == keep_id_.end()) return;
    TopicSeries& ts = *k->second;
    if (ts.fields.size() != d.sub->format->fields.size()) return;  // a resubscription with another format
    ts.timestamp_us.push_back(d.timestamp_us);
    for (std::size_t j = 0; j < ts.fields.size(); ++j) ts.values.push_back(d.Get(j));
  }
  void OnText(const LoggedText& t) override { c_.texts.push_back(t); }
  void OnDropout(std::uint16_t ms, std::uint64_t last) override { c_.dropouts.emplace_back(ms, last); }

 private:
  ULogContents& c_;
  const std::function<bool(const std::string&, std::uint8_t)>& keep_;
  std::map<std::uint16_t, std::size_t> index_;
  std::map<std::uint16_t, TopicSeries*> keep_id_;
};

}  // namespace

std::size_t BaseTypeSize(BaseType t) {
  switch (t) {
    case BaseType::kInt16:
    case BaseType::kUInt16:
      return 2;
    case BaseType::kInt32:
    case BaseType::kUInt32:
    case BaseType::kFloat:
      return 4;
    case BaseType::kInt64:
    case BaseType::kUInt64:
    case BaseType::kDouble:
      return 8;
    default:
      return 1;
  }
}

std::optional<BaseType> ParseBaseType(const std::string& n) {
  static const std::pair<const char*, BaseType> kTypes[] = {
      {"int8_t", BaseType::kInt8},     {"uint8_t", BaseType::kUInt8},   {"int16_t", BaseType::kInt16},
      {"uint16_t", BaseType::kUInt16}, {"int32_t", BaseType::kInt32},   {"uint32_t", BaseType::kUInt32},
      {"int64_t", BaseType::kInt64},   {"uint64_t", BaseType::kUInt64}, {"float", BaseType::kFloat},
      {"double", BaseType::kDouble},   {"bool", BaseType::kBool},       {"char", BaseType::kChar}};
  for (const auto& [s, t] : kTypes)
    if (n == s) return t;
  return std::nullopt;
}

int Format::FieldIndex(const std::string& n) const {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == n) return static_cast<int>(i);
  return -1;
}

int TopicSeries::FieldIndex(const std::string& n) const {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i] == n) return static_cast<int>(i);
  return -1;
}

double DataView::Get(std::size_t index) const {
  if (!sub || !sub->format || index >= sub->format->fields.size()) return std::numeric_limits<double>::quiet_NaN();
  const Field& f = sub->format->fields[index];
  if (f.offset + BaseTypeSize(f.type) > size) return std::numeric_limits<double>::quiet_NaN();
  return LoadAs(f.type, payload + f.offset);
}

const TopicSeries* ULogContents::Find(const std::string& topic, std::uint8_t multi_id) const {
  const auto it = series.find({topic, multi_id});
  return it == series.end() ? nullptr : &it->second;
}

ReadSummary ReadULog(std::istream& in, const std::string& origin, ULogVisitor& visitor) {
  StreamSource s(in);
  return Parser(s, origin, visitor).Run();
}

ReadSummary ReadULogFile(const std::string& path, ULogVisitor& visitor) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw LogFormatError(path + ": cannot open the file");
  return ReadULog(f, path, visitor);
}

ReadSummary ReadULogBytes(const std::uint8_t* data, std::size_t size, const std::string& origin, ULogVisitor& visitor) {
  MemorySource s(data, size);
  return Parser(s, origin, visitor).Run();
}

ULogContents CollectULogTopics(const std::string& path,
                               const std::function<bool(const std::string&, std::uint8_t)>& keep) {
  ULogContents c;
  CollectVisitor v(c, keep);
  c.summary = ReadULogFile(path, v);
  return c;
}

ULogContents CollectULogTopicsBytes(const std::uint8_t* data, std::size_t size, const std::string& origin,
                                    const std::function<bool(const std::string&, std::uint8_t)>& keep) {
  ULogContents c;
  CollectVisitor v(c, keep);
  c.summary = ReadULogBytes(data, size, origin, v);
  return c;
}

}  // namespace helisim::logs::ulog
