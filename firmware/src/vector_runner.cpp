// Test-vector interpreter; the directives are described at the top of the vectors file.
#include "vector_runner.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "protocol.h"

// The AVR build keeps the directive names in flash: its 2 KiB of RAM hold the string
// literals (.data) and the stack.
#ifdef __AVR__
#include <avr/pgmspace.h>
#define IS(text, literal) (strcmp_P((text), PSTR(literal)) == 0)
#else
#define IS(text, literal) (strcmp((text), (literal)) == 0)
#endif

namespace hm {

namespace {

// Small buffers: the AVR build runs in 2 KiB of RAM next to its string literals.
const uint8_t kQueueDepth = 1;
const uint8_t kReplyLength = 200;
const uint16_t kLineLength = 208;
const uint8_t kMaxTokens = 40;

// Records what the board asks the hardware to do.
class RecordingIo : public BoardIo {
 public:
  RecordingIo() : acknowledge(true), saved(-1), reply_count(0), relay_count(0) {}

  void reply(const char* line) override {
    if (reply_count < kQueueDepth) {
      strncpy(replies[reply_count], line, kReplyLength - 1);
      replies[reply_count][kReplyLength - 1] = '\0';
    }
    ++reply_count;
  }
  bool relay(const uint8_t* bytes, uint8_t length) override {
    if (relay_count < kQueueDepth) {
      memcpy(relays[relay_count], bytes, length);
      relay_lengths[relay_count] = length;
    }
    ++relay_count;
    return acknowledge;
  }
  void save(const AutonomousConfig&, uint8_t autostart) override {
    saved = static_cast<int8_t>(autostart);
    reply("OK");
  }
  void led(bool) override {}

  // Remove the oldest reply into `line`; false when none is queued.
  bool pop_reply(char* line) {
    if (reply_count == 0u) {
      return false;
    }
    if (line != NULL) {
      strcpy(line, replies[0]);
    }
    for (uint8_t i = 1; i < kQueueDepth; ++i) {
      strcpy(replies[i - 1], replies[i]);
    }
    --reply_count;
    return true;
  }
  bool pop_relay(uint8_t* bytes, uint8_t& length) {
    if (relay_count == 0u) {
      return false;
    }
    length = relay_lengths[0];
    if (bytes != NULL) {
      memcpy(bytes, relays[0], length);
    }
    for (uint8_t i = 1; i < kQueueDepth; ++i) {
      memcpy(relays[i - 1], relays[i], kMaxRelayBytes);
      relay_lengths[i - 1] = relay_lengths[i];
    }
    --relay_count;
    return true;
  }

  bool acknowledge;
  int8_t saved;
  uint8_t reply_count;
  uint8_t relay_count;
  char replies[kQueueDepth][kReplyLength];
  uint8_t relays[kQueueDepth][kMaxRelayBytes];
  uint8_t relay_lengths[kQueueDepth];
};

// Split `line` in place at blanks; drops a trailing comment. Returns the token count.
uint8_t split(char* line, char** tokens) {
  char* hash = strchr(line, '#');
  if (hash != NULL) {
    *hash = '\0';
  }
  uint8_t count = 0;
  char* cursor = line;
  while (*cursor != '\0' && count < kMaxTokens) {
    while (*cursor == ' ' || *cursor == '\t' || *cursor == '\r') {
      *cursor++ = '\0';
    }
    if (*cursor == '\0') {
      break;
    }
    tokens[count++] = cursor;
    while (*cursor != '\0' && *cursor != ' ' && *cursor != '\t' && *cursor != '\r') {
      ++cursor;
    }
  }
  return count;
}

// True when `text` is the tokens joined by single blanks (replies use single blanks).
bool equals_joined(const char* text, char** tokens, uint8_t count) {
  for (uint8_t i = 0; i < count; ++i) {
    if (i != 0u && *text++ != ' ') {
      return false;
    }
    const size_t length = strlen(tokens[i]);
    if (strncmp(text, tokens[i], length) != 0) {
      return false;
    }
    text += length;
  }
  return *text == '\0';
}

uint8_t parse_hex(char** tokens, uint8_t count, uint8_t* bytes) {
  for (uint8_t i = 0; i < count; ++i) {
    bytes[i] = static_cast<uint8_t>(strtoul(tokens[i], NULL, 16));
  }
  return count;
}

uint16_t counter_value(const Counters& counters, const char* name, bool& known) {
  known = true;
  if (IS(name, "frames")) return counters.frames;
  if (IS(name, "bad_frames")) return counters.bad_frames;
  if (IS(name, "link_lost")) return counters.link_lost;
  if (IS(name, "garbage")) return counters.garbage;
  if (IS(name, "clamped")) return counters.clamped;
  if (IS(name, "timeouts")) return counters.timeouts;
  if (IS(name, "errors")) return counters.errors;
  if (IS(name, "relay_failed")) return counters.relay_failed;
  known = false;
  return 0;
}

class CaseRunner {
 public:
  CaseRunner(Role role, TextOutput& output, const char* name)
      : io_(), board_(role, io_), output_(output), now_ms_(1000), failed_(false) {
    strncpy(name_, name, sizeof(name_) - 1);
    name_[sizeof(name_) - 1] = '\0';
  }

  bool failed() const { return failed_; }

  __attribute__((noinline)) void fail(uint16_t line_number, const char* message) {
    char number[8];
    snprintf(number, sizeof(number), "%u", static_cast<unsigned>(line_number));
    output_.write("FAIL ");
    output_.write(name_);
    output_.write(" line ");
    output_.write(number);
    output_.write(": ");
    output_.write(message);
    output_.write("\n");
    failed_ = true;
  }

  // Execute one directive (tokens[0] is the directive).
  void run(char** tokens, uint8_t count, uint16_t line_number) {
    uint8_t bytes[kMaxTokens];
    const char* directive = tokens[0];
    if (IS(directive, "host") || IS(directive, "slave")) {
      return;  // host: checked by the Python driver tests; slave: handled at case start
    }
    if (IS(directive, "send")) {
      const uint8_t n = parse_hex(tokens + 1, count - 1, bytes);
      for (uint8_t i = 0; i < n; ++i) {
        board_.receive(bytes[i], now_ms_);
      }
    } else if (IS(directive, "message")) {
      const uint8_t n = parse_hex(tokens + 1, count - 1, bytes);
      board_.receive_message(bytes, n, now_ms_);
    } else if (IS(directive, "wait")) {
      now_ms_ += strtoul(tokens[1], NULL, 10);
      board_.tick(now_ms_);
    } else if (IS(directive, "boot")) {
      if (count >= 2) {
        board_.set_reset_cause(static_cast<uint8_t>(strtoul(tokens[1], NULL, 16)));
      }
      board_.banner();
    } else if (IS(directive, "autostart") && count >= 2) {
      const AutonomousConfig config = board_.config();
      board_.autostart(config, static_cast<uint8_t>(strtoul(tokens[1], NULL, 10)), now_ms_);
    } else if (IS(directive, "random") && count >= 3) {
      // `random SEED N`: N bytes of a xorshift32 sequence, one per 174 us (57600 baud).
      uint32_t state = static_cast<uint32_t>(strtoul(tokens[1], NULL, 10)) | 1u;
      const uint32_t n = static_cast<uint32_t>(strtoul(tokens[2], NULL, 10));
      for (uint32_t i = 0; i < n; ++i) {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        board_.receive(static_cast<uint8_t>(state >> 24), now_ms_ + i / 6u);
        if (i % 120u == 119u) {
          board_.tick(now_ms_ + i / 6u);
        }
      }
      now_ms_ += n / 6u;
      while (io_.pop_reply(NULL)) {
      }
      while (io_.pop_relay(NULL, bytes[0])) {
      }
    } else if (IS(directive, "nack")) {
      io_.acknowledge = false;
    } else if (IS(directive, "expect") && count >= 2) {
      expect(tokens + 1, count - 1, line_number);
    } else {
      fail(line_number, "unknown directive, it was:");
      output_.write(directive);
      output_.write("\n");
    }
  }

 private:
  __attribute__((noinline)) void expect(char** tokens, uint8_t count, uint16_t line_number) {
    char message[64];
    const char* what = tokens[0];
    if (IS(what, "joints") || IS(what, "pulses")) {
      if (count != 1u + kJointsPerBoard) {
        fail(line_number, "need 8 values");
        return;
      }
      const bool pulses = what[0] == 'p';
      for (uint8_t i = 0; i < kJointsPerBoard; ++i) {
        const uint16_t tenths = board_.joint_tenths(i);
        const uint16_t actual =
            pulses ? pulse_us_for_tenths(tenths) : static_cast<uint16_t>((tenths + 5u) / 10u);
        const uint16_t wanted = static_cast<uint16_t>(strtoul(tokens[1 + i], NULL, 10));
        if (actual != wanted) {
          snprintf(message, sizeof(message), "%s[%u] is %u, expected %u", what,
                   static_cast<unsigned>(i), static_cast<unsigned>(actual),
                   static_cast<unsigned>(wanted));
          fail(line_number, message);
        }
      }
    } else if (IS(what, "protocol")) {
      check_number("protocol", board_.protocol(), tokens[1], line_number);
    } else if (IS(what, "frequency")) {
      check_number("frequency", board_.config().frequency_mhz, tokens[1], line_number);
    } else if (IS(what, "oscillator") && count == 5u) {
      const Oscillator& o = board_.config().joints[strtoul(tokens[1], NULL, 10) & 7u];
      check_number("A", static_cast<uint16_t>(o.amplitude_tenths), tokens[2], line_number);
      check_number("O", static_cast<uint16_t>(o.offset_tenths), tokens[3], line_number);
      check_number("PHI", static_cast<uint16_t>(o.phase_tenths), tokens[4], line_number);
    } else if (IS(what, "limp")) {
      for (uint8_t i = 0; i < kJointsPerBoard; ++i) {
        if (board_.joint_tenths(i) != kLimpTenths) {
          fail(line_number, "joint not limp");
        }
      }
    } else if (IS(what, "led")) {
      check_number("led", board_.led_on() ? 1u : 0u, tokens[1], line_number);
    } else if (IS(what, "mode")) {
      const char* actual = board_.autonomous() ? "autonomous" : "host";
      if (strcmp(actual, tokens[1]) != 0) {
        snprintf(message, sizeof(message), "mode is %s", actual);
        fail(line_number, message);
      }
    } else if (IS(what, "saved")) {
      const int8_t wanted = IS(tokens[1], "none")
                                ? static_cast<int8_t>(-1)
                                : static_cast<int8_t>(strtol(tokens[1], NULL, 10));
      if (io_.saved != wanted) {
        snprintf(message, sizeof(message), "saved is %d", static_cast<int>(io_.saved));
        fail(line_number, message);
      }
    } else if (IS(what, "reply")) {
      expect_reply(tokens + 1, static_cast<uint8_t>(count - 1), line_number);
    } else if (IS(what, "noreply")) {
      if (io_.pop_reply(NULL)) {
        fail(line_number, "unexpected reply");
      }
    } else if (IS(what, "relay")) {
      uint8_t wanted[kMaxTokens];
      uint8_t actual[kMaxRelayBytes];
      uint8_t length = 0;
      const uint8_t n = parse_hex(tokens + 1, count - 1, wanted);
      if (!io_.pop_relay(actual, length)) {
        fail(line_number, "nothing relayed");
      } else if (length != n || memcmp(actual, wanted, n) != 0) {
        snprintf(message, sizeof(message), "relayed %u bytes starting %02x",
                 static_cast<unsigned>(length), static_cast<unsigned>(actual[0]));
        fail(line_number, message);
      }
    } else if (IS(what, "norelay")) {
      uint8_t actual[kMaxRelayBytes];
      uint8_t length = 0;
      if (io_.pop_relay(actual, length)) {
        fail(line_number, "unexpected relay");
      }
    } else {
      bool known = false;
      const uint16_t actual = counter_value(board_.counters(), what, known);
      if (!known) {
        fail(line_number, "unknown expectation");
        return;
      }
      check_number(what, actual, tokens[1], line_number);
    }
  }

  __attribute__((noinline)) void expect_reply(char** tokens, uint8_t count,
                                              uint16_t line_number) {
    char reply[kReplyLength];
    if (!io_.pop_reply(reply)) {
      fail(line_number, "no reply");
    } else if (!equals_joined(reply, tokens, count)) {
      fail(line_number, "reply differs, it was:");
      output_.write(reply);
      output_.write("\n");
    }
  }

  void check_number(const char* what, uint16_t actual, const char* wanted_text,
                    uint16_t line_number) {
    const uint16_t wanted = static_cast<uint16_t>(strtoul(wanted_text, NULL, 10));
    if (actual != wanted) {
      char message[48];
      snprintf(message, sizeof(message), "%s is %u, expected %u", what,
               static_cast<unsigned>(actual), static_cast<unsigned>(wanted));
      fail(line_number, message);
    }
  }

  RecordingIo io_;
  Board board_;
  TextOutput& output_;
  uint32_t now_ms_;
  bool failed_;
  char name_[48];
};

// Run lines until "end"; returns false on failure.
__attribute__((noinline)) bool run_case(LineSource& source, TextOutput& output, const char* name, char* line,
              uint16_t& line_number) {
  char* tokens[kMaxTokens];
  // A "slave" line right after "case" selects the role; any other line is the first
  // directive, already split into `tokens`.
  Role role = kMaster;
  uint8_t pending = 0;
  if (source.next_line(line, kLineLength)) {
    ++line_number;
    pending = split(line, tokens);
    if (pending == 1u && IS(tokens[0], "slave")) {
      role = kSlave;
      pending = 0;
    }
  }
  CaseRunner runner(role, output, name);
  for (;;) {
    uint8_t n = pending;
    pending = 0;
    if (n == 0u) {
      if (!source.next_line(line, kLineLength)) {
        runner.fail(line_number, "missing end");
        break;
      }
      ++line_number;
      n = split(line, tokens);
      if (n == 0u) {
        continue;
      }
    }
    if (IS(tokens[0], "end")) {
      break;
    }
    runner.run(tokens, n, line_number);
  }
  if (!runner.failed()) {
    output.write("ok ");
    output.write(name);
    output.write("\n");
  }
  return !runner.failed();
}

}  // namespace

uint16_t run_vectors(LineSource& source, TextOutput& output) {
  char line[kLineLength];
  char* tokens[kMaxTokens];
  uint16_t line_number = 0;
  uint16_t cases = 0;
  uint16_t failures = 0;
  while (source.next_line(line, kLineLength)) {
    ++line_number;
    const uint8_t n = split(line, tokens);
    if (n == 0u) {
      continue;
    }
    if (strcmp(tokens[0], "case") != 0) {
      snprintf(line, kLineLength, "FAIL line %u: directive outside a case\n",
               static_cast<unsigned>(line_number));
      output.write(line);
      ++failures;
      continue;
    }
    // The case name lives in `line`, which run_case reuses for its own lines.
    char name[48];
    strncpy(name, n > 1u ? tokens[1] : "?", sizeof(name) - 1);
    name[sizeof(name) - 1] = '\0';
    ++cases;
    if (!run_case(source, output, name, line, line_number)) {
      ++failures;
    }
  }
  snprintf(line, kLineLength, "vectors: %u cases, %u failures\n",
           static_cast<unsigned>(cases), static_cast<unsigned>(failures));
  output.write(line);
  return failures;
}

}  // namespace hm
