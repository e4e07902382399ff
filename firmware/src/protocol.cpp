// hormodular board protocol: see protocol.h and docs/firmware-protocol.md.
#include "protocol.h"

#include <math.h>

// Reply texts live in flash on the AVR (its 2 KiB of RAM would otherwise hold them).
#ifdef __AVR__
#include <avr/pgmspace.h>
#else
#define PROGMEM
#define PSTR(text) (text)
#define pgm_read_byte(address) (*reinterpret_cast<const uint8_t*>(address))
#endif

namespace hm {

namespace {

const char kRoleNames[2][7] PROGMEM = {"master", "slave"};
const char kVersionText[] PROGMEM = "2.0";
// MCUSR bits 0..3: PORF, EXTRF, BORF, WDRF.
const char kResetNames[4][10] PROGMEM = {"power", "external", "brownout", "watchdog"};

// Append the decimal digits of `value` at `out`; returns the new end.
char* append_uint(char* out, uint32_t value) {
  char digits[10];
  uint8_t count = 0;
  do {
    digits[count++] = static_cast<char>('0' + value % 10u);
    value /= 10u;
  } while (value != 0u);
  while (count != 0u) {
    *out++ = digits[--count];
  }
  *out = '\0';
  return out;
}

// Append a text kept in flash (PSTR or PROGMEM).
char* append_text(char* out, const char* text) {
  for (char c = static_cast<char>(pgm_read_byte(text)); c != '\0';
       c = static_cast<char>(pgm_read_byte(++text))) {
    *out++ = c;
  }
  *out = '\0';
  return out;
}

char* append_field(char* out, const char* name, uint32_t value) {
  out = append_text(out, name);
  return append_uint(out, value);
}

// " reset=power+watchdog" (or " reset=none") from the MCUSR bits.
char* append_reset(char* out, uint8_t mcusr) {
  out = append_text(out, PSTR(" reset="));
  bool any = false;
  for (uint8_t bit = 0; bit < 4u; ++bit) {
    if ((mcusr & (1u << bit)) != 0u) {
      if (any) {
        out = append_text(out, PSTR("+"));
      }
      out = append_text(out, kResetNames[bit]);
      any = true;
    }
  }
  return any ? out : append_text(out, PSTR("none"));
}

bool confirmed(const uint8_t* bytes) {
  for (uint8_t i = 0; i < sizeof(kConfirm); ++i) {
    if (bytes[i] != kConfirm[i]) {
      return false;
    }
  }
  return true;
}

uint32_t read_uint32(const uint8_t* bytes) {
  return static_cast<uint32_t>(bytes[0]) | (static_cast<uint32_t>(bytes[1]) << 8) |
         (static_cast<uint32_t>(bytes[2]) << 16) | (static_cast<uint32_t>(bytes[3]) << 24);
}

int16_t read_int16(const uint8_t* bytes) {
  return static_cast<int16_t>(static_cast<uint16_t>(bytes[0]) |
                              (static_cast<uint16_t>(bytes[1]) << 8));
}

}  // namespace

int8_t payload_length(uint8_t command) {
  if ((command & 0xF0u) != 0x50u) {
    return -1;
  }
  if (command == kRelay) {
    return 1;  // the length byte; the parser then adds the message
  }
  if (command == kSetAll || command == kSetOne) {
    return frame_payload_length(command);
  }
  // Queries and the LED; the other commands do not exist in version 1 and are a
  // frame of their own, rejected when executed.
  return 0;
}

int8_t frame_payload_length(uint8_t command) {
  switch (command) {
    case kSetAll:
      return kJointsPerBoard;
    case kSetOne:
      return 2;
    case kRelay:
      return static_cast<int8_t>(kMaxRelayBytes);  // at most; at least 1
    case kIdentify:
    case kStatus:
    case kToggleLed:
      return 0;
    case kOscillator:
      return 7;
    case kFrequency:
      return 2;
    case kAutonomous:
    case kSave:
    case kSelectProtocol:
      return 1 + static_cast<int8_t>(sizeof(kConfirm));
    case kPhase:
      return 4;
    case kLinkTimeout:
      return 3;
    default:
      return -1;
  }
}

uint16_t crc16(const uint8_t* bytes, uint8_t length) {
  uint16_t crc = 0xFFFFu;
  for (uint8_t i = 0; i < length; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(bytes[i]) << 8));
    for (uint8_t bit = 0; bit < 8u; ++bit) {
      crc = (crc & 0x8000u) != 0u ? static_cast<uint16_t>((crc << 1) ^ 0x1021u)
                                  : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

int16_t cobs_decode(const uint8_t* in, uint8_t length, uint8_t* out) {
  uint8_t read = 0;
  uint8_t written = 0;
  while (read < length) {
    const uint8_t code = in[read++];
    if (code == 0u || read + code - 1u > length) {
      return -1;
    }
    for (uint8_t i = 1; i < code; ++i) {
      if (in[read] == 0u) {
        return -1;
      }
      out[written++] = in[read++];
    }
    if (code != 0xFFu && read < length) {
      out[written++] = 0u;
    }
  }
  return written;
}

uint16_t pulse_us_for_tenths(uint16_t tenths) {
  if (tenths > kMaxAngleTenths) {
    tenths = kMaxAngleTenths;
  }
  // 2000 us over 1800 tenths; the product needs 32 bits on a 16-bit-int target.
  const uint32_t span = static_cast<uint32_t>(kPulseMaxUs - kPulseMinUs);
  return static_cast<uint16_t>(kPulseMinUs +
                               (static_cast<uint32_t>(tenths) * span + kMaxAngleTenths / 2u) /
                                   kMaxAngleTenths);
}

uint16_t oscillator_tenths(const Oscillator& oscillator, uint16_t frequency_mhz,
                           uint32_t elapsed_ms, float gain) {
  // Position in the cycle in millionths, exact for any run time: (f mHz * t ms) mod 1e6.
  const uint32_t cycle_millionths = static_cast<uint32_t>(
      (static_cast<uint64_t>(frequency_mhz) * elapsed_ms) % 1000000ull);
  const float two_pi = 6.28318530718f;
  const float angle = two_pi * (static_cast<float>(cycle_millionths) * 1.0e-6f) +
                      static_cast<float>(oscillator.phase_tenths) * (two_pi / 3600.0f);
  float degrees = gain * (static_cast<float>(oscillator.amplitude_tenths) * 0.1f * sinf(angle) +
                          static_cast<float>(oscillator.offset_tenths) * 0.1f);
  if (degrees > 90.0f) {
    degrees = 90.0f;
  } else if (degrees < -90.0f) {
    degrees = -90.0f;
  }
  const float tenths = (degrees + 90.0f) * 10.0f + 0.5f;
  return static_cast<uint16_t>(tenths);
}

FrameParser::FrameParser()
    : in_frame_(false), command_(0), expected_(0), received_(0), last_ms_(0) {}

bool FrameParser::feed(uint8_t byte, uint32_t now_ms, Counters& counters) {
  if (in_frame_ && now_ms - last_ms_ > kFrameTimeoutMs) {
    in_frame_ = false;
    ++counters.timeouts;
  }
  last_ms_ = now_ms;
  if (!in_frame_) {
    const int8_t length = payload_length(byte);
    if (length < 0) {
      ++counters.garbage;
      return false;
    }
    command_ = byte;
    expected_ = static_cast<uint8_t>(length);
    received_ = 0;
    if (expected_ == 0u) {
      return true;
    }
    in_frame_ = true;
    return false;
  }
  payload_[received_++] = byte;
  if (command_ == kRelay && received_ == 1u) {
    if (byte == 0u || byte > kMaxRelayBytes) {
      in_frame_ = false;
      ++counters.errors;
      return false;
    }
    expected_ = static_cast<uint8_t>(1u + byte);
  }
  if (received_ < expected_) {
    return false;
  }
  in_frame_ = false;
  return true;
}

FrameDecoder::FrameDecoder() : count_(0), overflow_(false) {}

bool FrameDecoder::feed(uint8_t byte, Counters& counters) {
  if (byte != kFrameDelimiter) {
    if (count_ < kMaxEncoded) {
      encoded_[count_++] = byte;
    } else {
      overflow_ = true;
    }
    return false;
  }
  const uint8_t count = count_;
  const bool overflow = overflow_;
  count_ = 0;
  overflow_ = false;
  if (count == 0u && !overflow) {
    return false;  // back-to-back delimiters: an empty frame, nothing to do
  }
  const int16_t decoded = overflow ? -1 : cobs_decode(encoded_, count, decoded_);
  if (decoded < 4 || decoded_[1] != decoded - 4) {
    ++counters.bad_frames;
    return false;
  }
  const uint8_t body = static_cast<uint8_t>(decoded - 2);
  const uint16_t crc = static_cast<uint16_t>(decoded_[body] | (decoded_[body + 1u] << 8));
  if (crc16(decoded_, body) != crc) {
    ++counters.bad_frames;
    return false;
  }
  return true;
}

Board::Board(Role role, BoardIo& io)
    : role_(role),
      io_(io),
      protocol_(kProtocolVersion),
      led_(false),
      autonomous_(false),
      sync_slave_(false),
      autonomous_start_ms_(0),
      fade_ms_(0),
      last_sync_ms_(0),
      reset_cause_(0),
      link_timeout_ms_(0),
      link_action_(kHold),
      link_expired_(false),
      last_host_ms_(0) {
  counters_ = Counters();
  config_ = AutonomousConfig();
  for (uint8_t i = 0; i < kJointsPerBoard; ++i) {
    joints_[i] = kCentreTenths;
  }
}

void Board::banner() {
  char line[64];
  char* end = append_text(line, PSTR("Ok! hormodular-firmware "));
  end = append_text(end, kVersionText);
  end = append_text(end, PSTR(" "));
  end = append_text(end, kRoleNames[role_]);
  append_reset(end, reset_cause_);
  io_.reply(line);
}

void Board::add_uart_errors(uint16_t framing, uint16_t overrun, uint16_t dropped) {
  counters_.framing = static_cast<uint16_t>(counters_.framing + framing);
  counters_.overrun = static_cast<uint16_t>(counters_.overrun + overrun);
  counters_.rx_dropped = static_cast<uint16_t>(counters_.rx_dropped + dropped);
}

void Board::receive(uint8_t byte, uint32_t now_ms) {
  if (protocol_ == kLegacyProtocolVersion) {
    if (serial_v1_.feed(byte, now_ms, counters_)) {
      const uint8_t command = serial_v1_.command();
      const uint8_t* payload = serial_v1_.payload();
      uint8_t length = serial_v1_.length();
      if (command == kRelay) {  // v1 relay: length byte, then the message
        ++payload;
        --length;
      }
      // Version 1 carries no CRC: only the thesis' streaming commands and the queries.
      const bool legacy = command == kSetAll || command == kSetOne || command == kRelay ||
                          command == kIdentify || command == kStatus || command == kToggleLed;
      if (legacy) {
        execute(command, payload, length, now_ms, true);
      } else {
        ++counters_.errors;
      }
    }
    return;
  }
  if (serial_.feed(byte, counters_)) {
    execute(serial_.command(), serial_.payload(), serial_.length(), now_ms, true);
  }
}

void Board::receive_message(const uint8_t* bytes, uint8_t length, uint32_t now_ms) {
  if (length == 0u) {
    ++counters_.errors;
    return;
  }
  execute(bytes[0], bytes + 1, static_cast<uint8_t>(length - 1u), now_ms, false);
}

uint16_t Board::clamp_degrees(uint8_t value) {
  if (value > 180u) {
    ++counters_.clamped;
    value = 180u;
  }
  return static_cast<uint16_t>(value) * 10u;
}

int16_t Board::clamp_tenths(int16_t value, int16_t low, int16_t high) {
  if (value < low) {
    ++counters_.clamped;
    return low;
  }
  if (value > high) {
    ++counters_.clamped;
    return high;
  }
  return value;
}

void Board::reply_result(bool ok) { io_.reply(ok ? "OK" : "ER"); }

void Board::execute(uint8_t command, const uint8_t* payload, uint8_t length, uint32_t now_ms,
                    bool from_host) {
  const int8_t wanted = frame_payload_length(command);
  const bool length_ok = command == kRelay ? length >= 1u && length <= kMaxRelayBytes
                                           : wanted >= 0 && length == static_cast<uint8_t>(wanted);
  if (!length_ok) {
    ++counters_.errors;
    return;
  }
  if (from_host) {
    last_host_ms_ = now_ms;
    link_expired_ = false;
  }
  if (execute_command(command, payload, length, now_ms, from_host)) {
    ++counters_.frames;
  } else {
    ++counters_.errors;
  }
}

// One command with a payload of the right length; false when it is rejected.
bool Board::execute_command(uint8_t command, const uint8_t* payload, uint8_t length,
                            uint32_t now_ms, bool from_host) {
  switch (command) {
    case kSetAll:
      autonomous_ = false;
      for (uint8_t i = 0; i < kJointsPerBoard; ++i) {
        if (payload[i] != kKeepJoint) {
          joints_[i] = clamp_degrees(payload[i]);
        }
      }
      return true;
    case kSetOne:
      if (payload[0] >= kJointsPerBoard) {
        return false;
      }
      autonomous_ = false;
      if (payload[1] != kKeepJoint) {
        joints_[payload[0]] = clamp_degrees(payload[1]);
      }
      return true;
    case kRelay:
      if (role_ != kMaster) {
        return false;
      }
      if (length >= 2u && payload[0] == kAutonomous && payload[1] != 0u) {
        last_sync_ms_ = now_ms;  // the slave starts now: the next phase message in 1 s
      }
      if (!io_.relay(payload, length)) {
        ++counters_.relay_failed;
      }
      return true;
    case kIdentify:
      reply_identify();
      return true;
    case kStatus:
      // Counted before replying so the reply includes the status request itself.
      ++counters_.frames;
      reply_status();
      --counters_.frames;
      return true;
    case kOscillator: {
      if (payload[0] >= kJointsPerBoard) {
        reply_result(false);
        return false;
      }
      Oscillator& oscillator = config_.joints[payload[0]];
      oscillator.amplitude_tenths = clamp_tenths(read_int16(payload + 1), 0, 900);
      oscillator.offset_tenths = clamp_tenths(read_int16(payload + 3), -900, 900);
      int16_t phase = static_cast<int16_t>(read_int16(payload + 5) % 3600);
      if (phase < 0) {
        phase = static_cast<int16_t>(phase + 3600);
      }
      oscillator.phase_tenths = phase;
      reply_result(true);
      return true;
    }
    case kFrequency: {
      uint16_t frequency = static_cast<uint16_t>(static_cast<uint16_t>(payload[0]) |
                                                 (static_cast<uint16_t>(payload[1]) << 8));
      if (frequency > kMaxFrequencyMilliHz) {
        ++counters_.clamped;
        frequency = kMaxFrequencyMilliHz;
      }
      config_.frequency_mhz = frequency;
      reply_result(true);
      return true;
    }
    case kAutonomous:
      if (payload[0] > 2u || !confirmed(payload + 1)) {
        reply_result(false);
        return false;
      }
      if (payload[0] == 0u) {
        autonomous_ = false;
      } else {
        start_autonomous(payload[0], now_ms, 0);
      }
      reply_result(true);
      return true;
    case kSave:
      if (payload[0] > 2u || !confirmed(payload + 1)) {
        reply_result(false);
        return false;
      }
      io_.save(config_, payload[0]);  // replies OK once the bytes are written
      return true;
    case kPhase:
      if (role_ != kSlave || from_host) {
        return false;
      }
      if (autonomous_) {
        autonomous_start_ms_ = now_ms - read_uint32(payload);
      }
      return true;
    case kSelectProtocol:
      if (payload[0] != kLegacyProtocolVersion || !confirmed(payload + 1) || !from_host) {
        reply_result(false);
        return false;
      }
      reply_result(true);
      protocol_ = kLegacyProtocolVersion;
      return true;
    case kLinkTimeout:
      if (payload[2] > kLimp) {
        reply_result(false);
        return false;
      }
      link_timeout_ms_ = static_cast<uint16_t>(payload[0] | (payload[1] << 8));
      link_action_ = payload[2];
      last_host_ms_ = now_ms;
      reply_result(true);
      return true;
    case kToggleLed:
      led_ = !led_;
      io_.led(led_);
      return true;
    default:
      return false;
  }
}

void Board::start_autonomous(uint8_t mode, uint32_t now_ms, uint32_t fade_ms) {
  autonomous_ = true;
  sync_slave_ = mode == 2u && role_ == kMaster;
  autonomous_start_ms_ = now_ms;
  last_sync_ms_ = now_ms;
  fade_ms_ = fade_ms;
  tick(now_ms);
}

void Board::autostart(const AutonomousConfig& config, uint8_t mode, uint32_t now_ms) {
  config_ = config;
  start_autonomous(mode, now_ms, kSoftStartMs);
}

void Board::tick(uint32_t now_ms) {
  if (!autonomous_) {
    if (link_timeout_ms_ != 0u && !link_expired_ && now_ms - last_host_ms_ > link_timeout_ms_) {
      link_expired_ = true;
      ++counters_.link_lost;
      for (uint8_t i = 0; i < kJointsPerBoard && link_action_ != kHold; ++i) {
        joints_[i] = link_action_ == kLimp ? kLimpTenths : kCentreTenths;
      }
    }
    return;
  }
  const uint32_t elapsed = now_ms - autonomous_start_ms_;
  float gain = 1.0f;
  if (elapsed < fade_ms_) {
    gain = static_cast<float>(elapsed) / static_cast<float>(fade_ms_);
  }
  for (uint8_t i = 0; i < kJointsPerBoard; ++i) {
    joints_[i] = oscillator_tenths(config_.joints[i], config_.frequency_mhz, elapsed, gain);
  }
  if (sync_slave_ && now_ms - last_sync_ms_ >= kPhaseSyncPeriodMs) {
    last_sync_ms_ = now_ms;
    const uint8_t message[5] = {kPhase, static_cast<uint8_t>(elapsed),
                                static_cast<uint8_t>(elapsed >> 8),
                                static_cast<uint8_t>(elapsed >> 16),
                                static_cast<uint8_t>(elapsed >> 24)};
    if (!io_.relay(message, sizeof(message))) {
      ++counters_.relay_failed;
    }
  }
}

void Board::reply_identify() {
  char line[88];
  char* end = append_text(line, PSTR("ID hormodular-firmware "));
  end = append_text(end, kVersionText);
  end = append_field(end, PSTR(" protocol="), protocol_);
  end = append_text(end, PSTR(" role="));
  end = append_text(end, kRoleNames[role_]);
  end = append_field(end, PSTR(" joints="), kJointsPerBoard);
  append_reset(end, reset_cause_);
  io_.reply(line);
}

void Board::reply_status() {
  char line[232];  // 229 characters when every counter and reset bit is at its maximum
  char* end = append_field(line, PSTR("ST frames="), counters_.frames);
  end = append_field(end, PSTR(" bad_frames="), counters_.bad_frames);
  end = append_field(end, PSTR(" garbage="), counters_.garbage);
  end = append_field(end, PSTR(" clamped="), counters_.clamped);
  end = append_field(end, PSTR(" timeouts="), counters_.timeouts);
  end = append_field(end, PSTR(" errors="), counters_.errors);
  end = append_field(end, PSTR(" relay_failed="), counters_.relay_failed);
  end = append_field(end, PSTR(" framing="), counters_.framing);
  end = append_field(end, PSTR(" overrun="), counters_.overrun);
  end = append_field(end, PSTR(" rx_dropped="), counters_.rx_dropped);
  end = append_field(end, PSTR(" link_lost="), counters_.link_lost);
  end = append_field(end, PSTR(" led="), led_ ? 1u : 0u);
  end = append_text(end, autonomous_ ? PSTR(" mode=autonomous") : PSTR(" mode=host"));
  append_reset(end, reset_cause_);
  io_.reply(line);
}

}  // namespace hm
