// hormodular board protocol: frame parser and board state, free of any hardware.
//
// The same sources build the master firmware, the slave firmware, the host-side
// unit tests (g++) and the AVR-side unit tests (avr-g++), so everything here uses
// fixed-width integer types: on the ATmega328P `int` is 16 bits.
// The protocol itself is specified in docs/firmware-protocol.md.
#ifndef HORMODULAR_PROTOCOL_H
#define HORMODULAR_PROTOCOL_H

#include <stdint.h>

namespace hm {

const uint8_t kProtocolVersion = 2;
const uint8_t kLegacyProtocolVersion = 1;
const uint8_t kJointsPerBoard = 8;
const uint8_t kMaxRelayBytes = 16;
const uint8_t kMaxPayload = 1 + kMaxRelayBytes;  // v1 relay: length byte + message
const uint8_t kSlaveAddress = 2;                 // I2C address of the slave board
const uint16_t kFrameTimeoutMs = 50;             // v1: a frame must complete within this gap
const uint8_t kKeepJoint = 0xFF;                 // 0x50 value: leave this joint alone
const uint16_t kMaxAngleTenths = 1800;           // servo range 0..180 degrees
const uint16_t kCentreTenths = 900;
const uint16_t kMaxFrequencyMilliHz = 10000;     // autonomous oscillator: at most 10 Hz
const uint16_t kSoftStartMs = 2000;              // an autostart gait fades in over 2 s
const uint16_t kPhaseSyncPeriodMs = 1000;        // master -> slave phase message period

// v2 framing: 0x00 | COBS(command, length, payload..., CRC-16 low, high) | 0x00.
const uint8_t kFrameDelimiter = 0x00;
const uint8_t kMaxFramePayload = kMaxRelayBytes;               // the relay's message
const uint8_t kMaxDecoded = 2u + kMaxFramePayload + 2u;        // 20
const uint8_t kMaxEncoded = kMaxDecoded + 1u;                  // COBS adds one byte here
// Commands that write EEPROM or start motion carry this confirmation after their argument.
const uint8_t kConfirm[4] = {0x48, 0x4D, 0x4F, 0x4B};  // "HMOK"

// Servo pulse for an angle (thesis: 0.3 ms at 0 degrees, 2.3 ms at 180 degrees).
const uint16_t kPulseMinUs = 300;
const uint16_t kPulseMaxUs = 2300;
const uint16_t kLimpTenths = 0xFFFF;  // joint value: no pulses at all (servo limp)

enum Command : uint8_t {
  kSetAll = 0x50,       // 8 bytes, one per joint, degrees 0..180 (0xFF keeps)
  kSetOne = 0x51,       // index, degrees
  kRelay = 0x52,        // v2: 1..16 bytes sent to the slave board over I2C
  kIdentify = 0x53,     // replies "ID ..."
  kStatus = 0x54,       // replies "ST ..."
  kOscillator = 0x55,   // index, A, O, PHI as int16 little-endian tenths of a degree
  kFrequency = 0x56,    // uint16 little-endian millihertz
  kAutonomous = 0x57,   // 0 stop, 1 start, 2 start and keep the slave in phase; + kConfirm
  kSave = 0x58,         // 0 no autostart, 1 autostart, 2 autostart with slave sync; + kConfirm
  kPhase = 0x59,        // uint32 LE ms since the gait started (master -> slave)
  kSelectProtocol = 0x5A,  // 1: the serial link speaks version 1 until reset; + kConfirm
  kLinkTimeout = 0x5B,  // uint16 LE ms (0 = off), action 0 hold / 1 centre / 2 limp
  kToggleLed = 0x5F,    // no payload
};

enum Role : uint8_t { kMaster = 0, kSlave = 1 };

enum LinkAction : uint8_t { kHold = 0, kCentre = 1, kLimp = 2 };

// v1 payload length of a command (0x50 8, 0x51 2, 0x52 1 + its length byte, every
// other 0x5X 0), or -1 for a byte that is no command.
int8_t payload_length(uint8_t command);

// v2 payload length of a command: exact for all but the relay (1..16); -1 unknown.
int8_t frame_payload_length(uint8_t command);

// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor).
uint16_t crc16(const uint8_t* bytes, uint8_t length);

// COBS-decode `length` bytes (no delimiter) into `out` (room for `length` bytes);
// returns the decoded length, or -1 for a malformed block.
int16_t cobs_decode(const uint8_t* in, uint8_t length, uint8_t* out);

// Pulse width in microseconds for an angle in tenths of a degree (clamped to 0..1800).
uint16_t pulse_us_for_tenths(uint16_t tenths);

struct Counters {
  uint16_t frames;        // complete, valid frames executed
  uint16_t bad_frames;    // v2 frames dropped: CRC, length or COBS wrong, or too long
  uint16_t garbage;       // v1: bytes outside a frame that were no command
  uint16_t clamped;       // values out of range that were clamped
  uint16_t timeouts;      // v1: frames abandoned because the next byte came too late
  uint16_t errors;        // frames rejected (bad index, argument, confirmation...)
  uint16_t relay_failed;  // relays the I2C bus did not acknowledge, or could not carry
  uint16_t framing;       // UART framing errors (a byte without its stop bit)
  uint16_t overrun;       // UART overruns (bytes lost in the receiver)
  uint16_t rx_dropped;    // bytes lost because the receive buffer was full
  uint16_t link_lost;     // host-link timeouts that applied the safe action
};

struct Oscillator {
  int16_t amplitude_tenths;  // 0..900
  int16_t offset_tenths;     // -900..900
  int16_t phase_tenths;      // 0..3599
};

struct AutonomousConfig {
  Oscillator joints[kJointsPerBoard];
  uint16_t frequency_mhz;
};

// Hardware side effects the board asks for; the firmware, the unit tests and the
// slave's I2C input implement it.
class BoardIo {
 public:
  virtual void reply(const char* line) = 0;  // one line, no CR/LF
  // Queue a message for the slave board; false when it cannot be sent (counted as a
  // failed relay). A message the bus does not acknowledge later is reported through
  // Board::relay_failed().
  virtual bool relay(const uint8_t* bytes, uint8_t length) = 0;
  // Store the configuration; reply "OK" once it is written (EEPROM takes 3.3 ms a byte).
  virtual void save(const AutonomousConfig& config, uint8_t autostart) = 0;
  virtual void led(bool on) = 0;
};

// v1: accumulates bytes into frames; knows framing only, not meaning.
class FrameParser {
 public:
  FrameParser();
  // Feed one byte received at `now_ms`; true when a frame is complete (then read
  // command()/payload()). Abandons a partial frame whose previous byte is older than
  // kFrameTimeoutMs, and counts garbage, timeouts and bad relay lengths.
  bool feed(uint8_t byte, uint32_t now_ms, Counters& counters);
  uint8_t command() const { return command_; }
  const uint8_t* payload() const { return payload_; }
  uint8_t length() const { return received_; }
  bool idle() const { return !in_frame_; }

 private:
  bool in_frame_;
  uint8_t command_;
  uint8_t expected_;
  uint8_t received_;
  uint32_t last_ms_;
  uint8_t payload_[kMaxPayload];
};

// v2: collects the bytes between delimiters and checks COBS, length and CRC.
class FrameDecoder {
 public:
  FrameDecoder();
  // Feed one byte; true when a valid frame ended with this delimiter (then read
  // command()/payload()/length()). A bad frame is counted in `bad_frames`.
  bool feed(uint8_t byte, Counters& counters);
  uint8_t command() const { return decoded_[0]; }
  const uint8_t* payload() const { return decoded_ + 2; }
  uint8_t length() const { return decoded_[1]; }

 private:
  uint8_t encoded_[kMaxEncoded];
  uint8_t decoded_[kMaxEncoded];
  uint8_t count_;
  bool overflow_;
};

class Board {
 public:
  Board(Role role, BoardIo& io);
  // Byte from the host link (serial); executes completed frames.
  void receive(uint8_t byte, uint32_t now_ms);
  // One I2C message on the slave: exactly one command with its exact payload.
  void receive_message(const uint8_t* bytes, uint8_t length, uint32_t now_ms);
  // Advance the autonomous oscillators to `now_ms` (the 20 ms frame tick); also
  // sends the phase message to the slave and applies the host-link timeout.
  void tick(uint32_t now_ms);
  // Start from a saved configuration at power-on: fades in over kSoftStartMs.
  void autostart(const AutonomousConfig& config, uint8_t mode, uint32_t now_ms);
  void banner();
  // The reset cause (MCUSR bits as read at boot) for the banner, ID and status.
  void set_reset_cause(uint8_t mcusr) { reset_cause_ = mcusr; }
  // Errors the UART driver counted since the last call.
  void add_uart_errors(uint16_t framing, uint16_t overrun, uint16_t dropped);
  // A queued relay was not acknowledged (or the bus hung).
  void relay_failed() { ++counters_.relay_failed; }

  uint16_t joint_tenths(uint8_t index) const { return joints_[index]; }
  bool led_on() const { return led_; }
  bool autonomous() const { return autonomous_; }
  uint8_t protocol() const { return protocol_; }
  const Counters& counters() const { return counters_; }
  const AutonomousConfig& config() const { return config_; }

 private:
  void execute(uint8_t command, const uint8_t* payload, uint8_t length, uint32_t now_ms,
               bool from_host);
  bool execute_command(uint8_t command, const uint8_t* payload, uint8_t length,
                       uint32_t now_ms, bool from_host);
  void start_autonomous(uint8_t mode, uint32_t now_ms, uint32_t fade_ms);
  uint16_t clamp_degrees(uint8_t value);
  int16_t clamp_tenths(int16_t value, int16_t low, int16_t high);
  void reply_identify();
  void reply_status();
  void reply_result(bool ok);

  Role role_;
  BoardIo& io_;
  uint8_t protocol_;
  FrameParser serial_v1_;
  FrameDecoder serial_;
  Counters counters_;
  uint16_t joints_[kJointsPerBoard];
  bool led_;
  bool autonomous_;
  bool sync_slave_;
  uint32_t autonomous_start_ms_;
  uint32_t fade_ms_;
  uint32_t last_sync_ms_;
  uint8_t reset_cause_;
  uint16_t link_timeout_ms_;
  uint8_t link_action_;
  bool link_expired_;
  uint32_t last_host_ms_;
  AutonomousConfig config_;
};

// Servo angle (tenths, 0..1800) of an oscillator at `elapsed_ms` after the start:
// A*sin(2*pi*f*t + PHI) + O, clamped to [-90, 90] degrees, shifted by +90; `gain`
// (0..1) scales A and O (the soft start).
uint16_t oscillator_tenths(const Oscillator& oscillator, uint16_t frequency_mhz,
                           uint32_t elapsed_ms, float gain = 1.0f);

}  // namespace hm

#endif  // HORMODULAR_PROTOCOL_H
