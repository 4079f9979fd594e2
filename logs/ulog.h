#pragma once
/// \file
/// A streaming reader for PX4 ULog files (written in this project from the format description in the
/// PX4 documentation, docs/en/dev_log/ulog_file_format.md; no third-party ULog code).
///
/// File layout (little-endian): a 16-byte header (magic `55 4C 6F 67 01 12 35`, u8 version, u64 log
/// start time in us), then messages `u16 payload size, u8 type, payload`. Definitions: 'B' flag bits,
/// 'F' formats, 'I' info, 'M' multi-info, 'P' parameters, 'Q' default parameters. Data: 'A' subscribe,
/// 'R' unsubscribe, 'D' data, 'L'/'C' logged text, 'S' sync, 'O' dropout; 'I'/'M'/'P' may also appear
/// in the data section (a parameter change during the log carries the time of the last data message).
///
/// Robustness: every read is bounds-checked. A message that cannot be valid (a non-letter type byte,
/// a zero-size block, a data message for an unknown subscription or with a size that does not match
/// its format, a malformed definition) makes the reader search forward for the next sync marker
/// (`2F 73 13 20 25 0C BB 12`) and resume after it; the skipped bytes are reported as a SkippedRegion.
/// A message of an unknown but letter-valued type is skipped by its size (forward compatibility) and
/// reported. A truncated last message is dropped and reported. A bad header magic is reported and
/// the reader searches for the first sync marker. The reader throws (LogFormatError or
/// UnsupportedLogError) only when nothing usable is left, or for unknown incompatible flag bits.
///
/// Streaming: the file is read through a fixed window (messages are at most 65 538 bytes), each message
/// is handed to a ULogVisitor and forgotten, so memory is independent of the log length beyond what
/// the visitor keeps. CollectULogTopics() is a convenience visitor that keeps selected topics.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "logs/errors.h"

namespace helisim::logs::ulog {

/// The log uses incompatible flag bits this reader does not know (it must refuse to read it).
struct UnsupportedLogError : LogFormatError {
  using LogFormatError::LogFormatError;
};

/// Scalar ULog base types.
enum class BaseType : std::uint8_t {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kBool,
  kChar
};

/// Size in bytes of a base type.
std::size_t BaseTypeSize(BaseType t);
/// Parses "float", "uint8_t", ...; nullopt for a non-base type name.
std::optional<BaseType> ParseBaseType(const std::string& name);

/// One scalar field of a flattened format. Nested types and arrays are flattened to scalars:
/// `float[3] xyz` -> `xyz[0]`, `xyz[1]`, `xyz[2]`; a nested `pos_t p` -> `p.x`, ...; an array of a
/// nested type `pos_t[2] q` -> `q[0].x`, ... Fields named `_padding*` are not listed (their bytes still
/// count for the offsets). `char[N]` arrays are listed element-wise like other arrays.
struct Field {
  std::string name;  ///< flattened name
  BaseType type = BaseType::kUInt8;
  std::size_t offset = 0;  ///< byte offset in the data payload after the u16 msg_id
};

/// A resolved (flattened) message format.
struct Format {
  std::string name;
  std::vector<Field> fields;
  std::size_t size = 0;                         ///< full size of the message in bytes (with padding)
  std::size_t min_size = 0;                     ///< size without trailing top-level padding (PX4 does not log it)
  std::optional<std::size_t> timestamp_offset;  ///< offset of the top-level `uint64_t timestamp`
  /// Index of a flattened field by name, or -1.
  int FieldIndex(const std::string& field_name) const;
};

/// The file header and the 'B' flag bits message.
struct Header {
  bool magic_ok = false;                            ///< the 16-byte header had the ULog magic
  std::uint8_t version = 0;                         ///< file format version
  std::uint64_t start_time_us = 0;                  ///< log start time (us, autopilot clock; the clock of `timestamp`)
  bool has_flags = false;                           ///< a 'B' message was found
  std::array<std::uint8_t, 8> compat_flags{};       ///< compat[0] bit 0: default parameters ('Q') present
  std::array<std::uint8_t, 8> incompat_flags{};     ///< incompat[0] bit 0: appended data (see offsets)
  std::array<std::uint64_t, 3> appended_offsets{};  ///< absolute file offsets of appended data (0: none)
};

/// A subscription ('A'): a topic instance and the id of its data messages.
struct Subscription {
  std::uint16_t msg_id = 0;
  std::uint8_t multi_id = 0;  ///< instance of a multi-instance topic
  std::string topic;
  std::shared_ptr<const Format> format;
};

/// A value of an info, multi-info or parameter message, decoded.
struct Value {
  std::string type;  ///< ULog type string, e.g. "char[40]", "int32_t", "float"
  std::string key;
  std::string text;     ///< for char arrays: the string; else the number printed
  double number = 0.0;  ///< for numeric scalars
  bool is_string = false;
};

/// One data message, valid only during the OnData call.
struct DataView {
  const Subscription* sub = nullptr;
  const std::uint8_t* payload = nullptr;  ///< bytes after the msg_id
  std::size_t size = 0;                   ///< payload bytes (>= sub->format->min_size)
  std::uint64_t timestamp_us = 0;         ///< the `timestamp` field (0 without one)
  std::uint64_t file_offset = 0;          ///< offset of the message header in the file
  /// Value of flattened field `index` as double (bytes beyond `size`, i.e. omitted trailing padding,
  /// are never read: a field there reads as NaN).
  double Get(std::size_t index) const;
};

/// Logged text ('L', or tagged 'C').
struct LoggedText {
  std::uint8_t level = 0;  ///< syslog level as ASCII digit '0'..'7'
  std::uint64_t timestamp_us = 0;
  std::string text;
  std::optional<std::uint16_t> tag;  ///< for tagged messages ('C')
};

/// A region of the file that was skipped.
struct SkippedRegion {
  std::uint64_t offset = 0;  ///< file offset (bytes)
  std::uint64_t bytes = 0;
  std::string reason;
};

/// Receives the messages of a log in file order. Every method has an empty default.
class ULogVisitor {
 public:
  virtual ~ULogVisitor() = default;
  /// Header and flags (called once, after the 'B' message or when the first other message is seen).
  virtual void OnHeader(const Header& /*header*/) {}
  /// A format definition (resolved lazily at the first subscription using it; this passes the name
  /// and the raw definition text).
  virtual void OnFormatText(const std::string& /*name*/, const std::string& /*definition*/) {}
  /// 'I' (multi = false) or 'M' (multi = true, continued = the value continues the previous one).
  virtual void OnInfo(const Value& /*v*/, bool /*multi*/, bool /*continued*/) {}
  /// 'P': a parameter; `timestamp_us` = 0 for the initial values, else the time of the last data
  /// message before the change (us; the header start time if no data message came before it).
  virtual void OnParameter(const Value& /*v*/, std::uint64_t /*timestamp_us*/) {}
  /// 'Q': a default parameter; `default_types` bit 0 = system default, bit 1 = airframe default.
  virtual void OnDefaultParameter(const Value& /*v*/, std::uint8_t /*default_types*/) {}
  virtual void OnSubscription(const Subscription& /*s*/) {}
  virtual void OnUnsubscription(std::uint16_t /*msg_id*/) {}
  virtual void OnData(const DataView& /*d*/) {}
  virtual void OnText(const LoggedText& /*t*/) {}
  /// 'O': `duration_ms` of lost data after the data message at `last_timestamp_us`.
  virtual void OnDropout(std::uint16_t /*duration_ms*/, std::uint64_t /*last_timestamp_us*/) {}
  virtual void OnSync(std::uint64_t /*file_offset*/) {}
  virtual void OnSkipped(const SkippedRegion& /*r*/) {}
};

/// What a read found, apart from what the visitor kept.
struct ReadSummary {
  std::string origin;  ///< file name (for messages)
  Header header;
  std::uint64_t bytes = 0;          ///< bytes read
  std::uint64_t messages = 0;       ///< valid messages
  std::uint64_t data_messages = 0;  ///< valid 'D' messages delivered
  std::uint64_t text_messages = 0;  ///< 'L' and 'C'
  std::uint64_t dropouts = 0;       ///< 'O' messages
  std::uint64_t dropout_ms = 0;     ///< their total duration (ms)
  std::uint64_t syncs = 0;
  std::vector<SkippedRegion> skipped;  ///< what was skipped, in file order (merged where adjacent)
};

/// Reads a ULog from a stream. `origin` names it in messages. Throws UnsupportedLogError for unknown
/// incompatible flag bits, LogFormatError when nothing usable is left (no valid message after the
/// header, or a bad header and no sync marker); the message names the origin, offset and reason.
ReadSummary ReadULog(std::istream& in, const std::string& origin, ULogVisitor& visitor);
/// Reads a ULog file (LogFormatError if it cannot be opened).
ReadSummary ReadULogFile(const std::string& path, ULogVisitor& visitor);
/// Reads a ULog held in memory.
ReadSummary ReadULogBytes(const std::uint8_t* data, std::size_t size, const std::string& origin, ULogVisitor& visitor);

/// Samples of one topic instance kept by CollectULogTopics: one row per message.
struct TopicSeries {
  std::string topic;
  std::uint8_t multi_id = 0;
  std::vector<std::string> fields;          ///< flattened field names (columns of `values`)
  std::vector<std::uint64_t> timestamp_us;  ///< per message
  std::vector<double> values;               ///< row-major: values[i * fields.size() + j]
  std::size_t rows() const { return timestamp_us.size(); }
  double at(std::size_t row, std::size_t col) const { return values[row * fields.size() + col]; }
  int FieldIndex(const std::string& name) const;
};

/// Everything but the data of a log, plus the kept topics.
struct ULogContents {
  ReadSummary summary;
  std::vector<Value> info;                                         ///< 'I' and 'M' (continued multi-info appended)
  std::vector<std::pair<Value, std::uint64_t>> parameters;         ///< 'P' in file order, with time (0 = initial)
  std::vector<std::pair<Value, std::uint8_t>> default_parameters;  ///< 'Q'
  std::vector<LoggedText> texts;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> dropouts;  ///< (ms, last timestamp us)
  /// All subscriptions (msg_id order), with their message count and first/last timestamp.
  struct TopicInfo {
    Subscription sub;
    std::uint64_t count = 0;
    std::uint64_t first_us = 0, last_us = 0;  ///< first and last `timestamp` in file order (us)
    std::uint64_t min_us = 0, max_us = 0;     ///< smallest and largest `timestamp` (us)
    std::uint64_t zero_stamped = 0;           ///< messages with `timestamp` 0 (published without a clock)
    std::uint64_t min_stamped_us = 0;         ///< smallest non-zero `timestamp` (0: none)
  };
  std::vector<TopicInfo> topics;
  /// Kept topic series, keyed by (topic, multi_id).
  std::map<std::pair<std::string, std::uint8_t>, TopicSeries> series;
  /// The series of `topic` instance `multi_id`, or nullptr.
  const TopicSeries* Find(const std::string& topic, std::uint8_t multi_id = 0) const;
};

/// Reads a ULog file and keeps the data of the topics for which `keep(topic, multi_id)` is true
/// (nullptr: keep none), with all metadata. Throws like ReadULog.
ULogContents CollectULogTopics(const std::string& path,
                               const std::function<bool(const std::string&, std::uint8_t)>& keep);
/// The same for a ULog held in memory.
ULogContents CollectULogTopicsBytes(const std::uint8_t* data, std::size_t size, const std::string& origin,
                                    const std::function<bool(const std::string&, std::uint8_t)>& keep);

}  // namespace helisim::logs::ulog
