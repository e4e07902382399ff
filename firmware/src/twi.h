// I2C (TWI) at 100 kHz without the Arduino Wire library.
//
// Master: a queue of write transactions driven by a short interrupt (no busy-wait in
// any interrupt: the stop condition is only requested there), a bus-hang timeout in
// the loop and the 9-clock bus recovery. Slave: a lean interrupt that writes the
// received bytes straight into a ring of messages (Wire's receive callback held
// interrupts off for 60 us on the slave and so stretched its servo pulses).
#ifndef HORMODULAR_TWI_H
#define HORMODULAR_TWI_H

#include <stdint.h>

namespace hm {
namespace twi {

const uint8_t kMaxMessage = 16;
const uint16_t kHangTimeoutUs = 3000;  // a 16-byte write takes 1.5 ms at 100 kHz

// --- master ---
void begin_master();
// Queue one write to `address`; false when the queue is full (nothing is sent).
bool queue(uint8_t address, const uint8_t* bytes, uint8_t length);
// Call from the loop with micros(): starts queued transfers, detects a hung bus
// (then recovers it with 9 clocks and a stop). Returns the transfers that failed
// (not acknowledged, arbitration lost or hung) since the previous call.
uint8_t poll(uint32_t now_us);
// Bus recoveries performed so far.
uint16_t recoveries();

// --- slave ---
void begin_slave(uint8_t address);
// Copy the oldest received message into `bytes` (room for kMaxMessage + 1); returns
// its length, 0 when none is waiting.
uint8_t next_message(uint8_t* bytes);
// Messages dropped because the ring was full or they were too long.
uint16_t dropped_messages();

}  // namespace twi
}  // namespace hm

#endif  // HORMODULAR_TWI_H
