// hormodular board firmware (Arduino-style setup/loop against Debian's arduino-core-avr).
//
// One source for both boards: built with -DHM_SLAVE_BOARD it is the slave board, which
// takes its commands from the I2C bus (address 2) instead of relaying them there.
// UART0 runs at 57600 baud 8N1 on both boards; the protocol is docs/firmware-protocol.md.
#include <Arduino.h>
#include <Wire.h>
#include <avr/eeprom.h>
#include <util/atomic.h>

#include "protocol.h"
#include "servo_timer.h"

namespace {

const uint32_t kBaud = 57600;
const uint16_t kUbrr = 34;  // with U2X: 16 MHz / (8 * 35) = 57,143 baud (-0.79 %)
const uint8_t kLedPin = 13;
const uint16_t kOscillatorPeriodMs = 20;  // autonomous joints follow the 50 Hz servo frame
const uint32_t kI2cTimeoutUs = 3000;      // a missing slave must never hang the master
const uint16_t kEepromMagic = 0x4D48;     // "HM"

#ifdef HM_SLAVE_BOARD
const hm::Role kRole = hm::kSlave;
#else
const hm::Role kRole = hm::kMaster;
#endif

struct SavedConfig {
  uint16_t magic;
  uint8_t version;
  uint8_t autostart;
  hm::AutonomousConfig config;
  uint8_t checksum;
};

uint8_t checksum_of(const SavedConfig& saved) {
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(&saved);
  uint8_t sum = 0x5A;
  for (uint16_t i = 0; i < sizeof(SavedConfig) - 1u; ++i) {
    sum = static_cast<uint8_t>((sum << 1 | sum >> 7) ^ bytes[i]);
  }
  return sum;
}

class FirmwareIo : public hm::BoardIo {
 public:
  void reply(const char* line) override {
    Serial.print(line);
    Serial.print("\r\n");
  }
  bool relay(const uint8_t* bytes, uint8_t length) override {
    Wire.beginTransmission(hm::kSlaveAddress);
    Wire.write(bytes, length);
    return Wire.endTransmission() == 0;
  }
  void save(const hm::AutonomousConfig& config, bool autostart) override {
    SavedConfig saved;
    saved.magic = kEepromMagic;
    saved.version = hm::kProtocolVersion;
    saved.autostart = autostart ? 1u : 0u;
    saved.config = config;
    saved.checksum = checksum_of(saved);
    eeprom_update_block(&saved, reinterpret_cast<void*>(0), sizeof(saved));
  }
  void led(bool on) override { digitalWrite(kLedPin, on ? HIGH : LOW); }
};

FirmwareIo g_io;
hm::Board g_board(kRole, g_io);
uint32_t g_last_tick_ms = 0;

#ifdef HM_SLAVE_BOARD
// I2C messages arrive in the TWI interrupt; the loop executes them.
const uint8_t kMessageSlots = 4;
volatile uint8_t g_message_lengths[kMessageSlots];
uint8_t g_messages[kMessageSlots][hm::kMaxPayload + 1];
volatile uint8_t g_message_head = 0;  // next slot the interrupt fills
uint8_t g_message_tail = 0;           // next slot the loop executes

void on_i2c_receive(int count) {
  const uint8_t slot = g_message_head;
  const uint8_t next = static_cast<uint8_t>((slot + 1u) % kMessageSlots);
  uint8_t length = 0;
  while (Wire.available() > 0) {
    const int value = Wire.read();
    if (next != g_message_tail && length < sizeof(g_messages[0])) {
      g_messages[slot][length++] = static_cast<uint8_t>(value);
    }
  }
  (void)count;
  if (next != g_message_tail && length > 0u) {  // a full queue drops the message
    g_message_lengths[slot] = length;
    g_message_head = next;
  }
}

void execute_i2c_messages(uint32_t now_ms) {
  while (g_message_tail != g_message_head) {
    g_board.receive_message(g_messages[g_message_tail], g_message_lengths[g_message_tail],
                            now_ms);
    g_message_tail = static_cast<uint8_t>((g_message_tail + 1u) % kMessageSlots);
  }
}
#endif

void load_saved_config(uint32_t now_ms) {
  SavedConfig saved;
  eeprom_read_block(&saved, reinterpret_cast<const void*>(0), sizeof(saved));
  if (saved.magic == kEepromMagic && saved.version == hm::kProtocolVersion &&
      saved.checksum == checksum_of(saved) && saved.autostart == 1u) {
    g_board.start_autonomous(saved.config, now_ms);
  }
}

uint16_t g_pulse_us[hm::kServoCount];

// Hand changed widths to the timer; unchanged ones are skipped, which keeps the
// interrupt-free sections (and so the servo edge jitter) rare.
void update_servos() {
  for (uint8_t i = 0; i < hm::kServoCount; ++i) {
    const uint16_t pulse = hm::pulse_us_for_tenths(g_board.joint_tenths(i));
    if (pulse != g_pulse_us[i]) {
      g_pulse_us[i] = pulse;
      hm::servo_set_pulse_us(i, pulse);
    }
  }
}

}  // namespace

void setup() {
  pinMode(kLedPin, OUTPUT);
  digitalWrite(kLedPin, LOW);
  const uint16_t centre = hm::pulse_us_for_tenths(hm::kCentreTenths);
  for (uint8_t i = 0; i < hm::kServoCount; ++i) {
    g_pulse_us[i] = centre;
  }
  hm::servos_begin(centre);
#ifdef HM_SLAVE_BOARD
  Wire.begin(hm::kSlaveAddress);
  Wire.onReceive(on_i2c_receive);
#else
  Wire.begin();
  Wire.setWireTimeout(kI2cTimeoutUs, true);
#endif
  Serial.begin(kBaud);
  // The Arduino core turns U2X off for 57600 baud at 16 MHz (UBRR0 = 16: 58,824 baud,
  // +2.12 %, beyond the datasheet's +-2 %); U2X with UBRR0 = 34 is 57,143 baud, -0.79 %.
  UCSR0A = _BV(U2X0);
  UBRR0 = kUbrr;
  load_saved_config(millis());
  update_servos();
  g_board.banner();
}

void loop() {
  const uint32_t now = millis();
  while (Serial.available() > 0) {
    g_board.receive(static_cast<uint8_t>(Serial.read()), millis());
  }
#ifdef HM_SLAVE_BOARD
  execute_i2c_messages(now);
#endif
  if (g_board.autonomous() && now - g_last_tick_ms >= kOscillatorPeriodMs) {
    g_last_tick_ms = now;
    g_board.tick(now);
  }
  update_servos();
}
