// hormodular board firmware (Arduino-style setup/loop against Debian's arduino-core-avr).
//
// One source for both boards: built with -DHM_SLAVE_BOARD it is the slave board, which
// takes its commands from the I2C bus (address 2) instead of relaying them there.
// UART0 runs at 57600 baud 8N1 on both boards; the protocol is docs/firmware-protocol.md.
// The Arduino core provides millis()/micros() and the pin helpers only: the UART and
// I2C drivers are our own (uart.cpp, twi.cpp), the servos run from Timer1.
#include <Arduino.h>
#include <avr/eeprom.h>
#include <avr/wdt.h>
#include <util/atomic.h>

#include "protocol.h"
#include "servo_timer.h"
#include "twi.h"
#include "uart.h"

// The reset cause, read before anything clears it (.init3 runs before the C++ runtime).
// Optiboot (the Uno-style bootloader) clears MCUSR itself and hands its value over in
// r2; read that when MCUSR is empty. The watchdog is switched off here: after a
// watchdog reset it stays on at 16 ms and would reset the board again during setup.
uint8_t g_reset_cause __attribute__((section(".noinit")));
extern "C" void read_reset_cause() __attribute__((naked, used, section(".init3")));
extern "C" void read_reset_cause() {
  uint8_t from_bootloader;
  asm volatile("mov %0, r2" : "=r"(from_bootloader));
  const uint8_t mcusr = MCUSR;
  g_reset_cause = static_cast<uint8_t>((mcusr != 0u ? mcusr : from_bootloader) & 0x0Fu);
  MCUSR = 0;
  wdt_disable();
}

namespace {

const uint8_t kLedPin = 13;
const uint16_t kOscillatorPeriodMs = 20;  // autonomous joints follow the 50 Hz servo frame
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

// EEPROM writes take 3.3 ms per byte on the chip: one byte per loop pass, never
// waiting, so the servos and oscillators keep running while a gait is saved.
SavedConfig g_saving;
uint8_t g_save_index = sizeof(SavedConfig);  // sizeof: nothing to write
bool g_save_reply = false;                   // "OK" is due once the last byte is written

void eeprom_step() {
  if (g_save_reply && eeprom_is_ready()) {
    g_save_reply = false;
    hm::uart::print("OK\r\n");
    return;
  }
  if (g_save_index >= sizeof(SavedConfig) || !eeprom_is_ready()) {
    return;
  }
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(&g_saving);
  uint8_t* address = reinterpret_cast<uint8_t*>(static_cast<uintptr_t>(g_save_index));
  if (eeprom_read_byte(address) != bytes[g_save_index]) {
    eeprom_write_byte(address, bytes[g_save_index]);  // starts the write, returns at once
  }
  ++g_save_index;
  g_save_reply = g_save_index == sizeof(SavedConfig);  // done once the last write ends
}

class FirmwareIo : public hm::BoardIo {
 public:
  void reply(const char* line) override {
    hm::uart::print(line);
    hm::uart::print("\r\n");
  }
  bool relay(const uint8_t* bytes, uint8_t length) override {
#ifdef HM_SLAVE_BOARD
    (void)bytes;
    (void)length;
    return false;
#else
    return hm::twi::queue(hm::kSlaveAddress, bytes, length);
#endif
  }
  void save(const hm::AutonomousConfig& config, uint8_t autostart) override {
    g_saving.magic = kEepromMagic;
    g_saving.version = hm::kProtocolVersion;
    g_saving.autostart = autostart;
    g_saving.config = config;
    g_saving.checksum = checksum_of(g_saving);
    g_save_index = 0;
  }
  void led(bool on) override { digitalWrite(kLedPin, on ? HIGH : LOW); }
};

FirmwareIo g_io;
hm::Board g_board(kRole, g_io);
uint32_t g_last_tick_ms = 0;

void load_saved_config(uint32_t now_ms) {
  SavedConfig saved;
  eeprom_read_block(&saved, reinterpret_cast<const void*>(0), sizeof(saved));
  if (saved.magic == kEepromMagic && saved.version == hm::kProtocolVersion &&
      saved.checksum == checksum_of(saved) && saved.autostart != 0u && saved.autostart <= 2u) {
    g_board.autostart(saved.config, saved.autostart, now_ms);
  }
}

uint16_t g_pulse_us[hm::kServoCount];

// Hand changed widths to the timer; unchanged ones are skipped, which keeps the
// interrupt-free sections rare.
void update_servos() {
  for (uint8_t i = 0; i < hm::kServoCount; ++i) {
    const uint16_t tenths = g_board.joint_tenths(i);
    const uint16_t pulse = tenths == hm::kLimpTenths ? 0u : hm::pulse_us_for_tenths(tenths);
    if (pulse != g_pulse_us[i]) {
      g_pulse_us[i] = pulse;
      hm::servo_set_pulse_us(i, pulse);
    }
  }
}

void take_uart_errors() {
  uint16_t framing;
  uint16_t overrun;
  uint16_t dropped;
  hm::uart::take_errors(framing, overrun, dropped);
  if ((framing | overrun | dropped) != 0u) {
    g_board.add_uart_errors(framing, overrun, dropped);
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
  hm::twi::begin_slave(hm::kSlaveAddress);
#else
  hm::twi::begin_master();
#endif
  hm::uart::begin();
  g_board.set_reset_cause(g_reset_cause);
  load_saved_config(millis());
  update_servos();
  wdt_enable(WDTO_500MS);  // the loop passes in well under 1 ms; a hang resets the board
  g_board.banner();
}

void loop() {
  wdt_reset();
  const uint32_t now = millis();
  for (int16_t byte = hm::uart::read(); byte >= 0; byte = hm::uart::read()) {
    g_board.receive(static_cast<uint8_t>(byte), millis());
  }
  take_uart_errors();
#ifdef HM_SLAVE_BOARD
  uint8_t message[hm::twi::kMaxMessage + 1];
  for (uint8_t n = hm::twi::next_message(message); n != 0u; n = hm::twi::next_message(message)) {
    g_board.receive_message(message, n, now);
  }
#else
  for (uint8_t failed = hm::twi::poll(micros()); failed != 0u; --failed) {
    g_board.relay_failed();
  }
#endif
  if (now - g_last_tick_ms >= kOscillatorPeriodMs) {
    g_last_tick_ms = now;
    g_board.tick(now);
  }
  eeprom_step();
  update_servos();
}
