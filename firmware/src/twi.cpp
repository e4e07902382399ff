// I2C master and slave; see twi.h. Status codes: ATmega328P datasheet, tables 22-2, 22-3.
#include "twi.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <string.h>
#include <util/atomic.h>
#include <util/delay.h>

namespace hm {
namespace twi {

namespace {

const uint8_t kTwbr100k = 72;  // SCL = 16 MHz / (16 + 2 * 72 * 1) = 100 kHz
const uint8_t kRun = _BV(TWINT) | _BV(TWEN) | _BV(TWIE);
const uint8_t kSlaveRun = kRun | _BV(TWEA);
const uint8_t kSda = _BV(PC4);
const uint8_t kScl = _BV(PC5);

// master
const uint8_t kQueueDepth = 4;
uint8_t g_queue[kQueueDepth][kMaxMessage];
uint8_t g_queue_length[kQueueDepth];
uint8_t g_queue_address[kQueueDepth];
uint8_t g_queue_head = 0;          // next free slot (loop)
volatile uint8_t g_queue_tail = 0;  // slot being sent (loop advances when done)
volatile uint8_t g_sent = 0;        // bytes of the current message sent
volatile uint8_t g_state = 0;       // 0 idle, 1 busy, 2 done ok, 3 failed
uint32_t g_started_us = 0;
uint8_t g_failed = 0;
uint16_t g_recoveries = 0;

// slave
const uint8_t kSlots = 4;
uint8_t g_messages[kSlots + 1][kMaxMessage + 1];  // the extra slot takes what is dropped
volatile uint8_t g_message_length[kSlots];
volatile uint8_t g_message_head = 0;  // slot the interrupt fills
volatile uint8_t g_message_tail = 0;  // slot the loop reads next
volatile uint8_t g_receiving = 0;     // length so far of the message being received
volatile uint8_t g_slot = 0;          // where it goes (kSlots: nowhere, dropped)
volatile uint16_t g_dropped = 0;
volatile bool g_is_master = false;

void bus_init() {
  TWSR = 0;  // prescaler 1
  TWBR = kTwbr100k;
}

// Free a slave that holds SDA low (it is mid-byte after a reset of ours): up to nine
// clocks until it releases SDA, then a stop. Called from the loop, never an interrupt.
void recover_bus() {
  TWCR = 0;
  DDRC &= static_cast<uint8_t>(~(kSda | kScl));
  PORTC |= kSda | kScl;  // released, with the internal pull-ups
  for (uint8_t i = 0; i < 9u; ++i) {
    PORTC &= static_cast<uint8_t>(~kScl);
    DDRC |= kScl;  // SCL low
    _delay_us(5);
    DDRC &= static_cast<uint8_t>(~kScl);
    PORTC |= kScl;  // SCL released
    _delay_us(5);
  }
  PORTC &= static_cast<uint8_t>(~kSda);
  DDRC |= kSda;  // SDA low while SCL is high...
  _delay_us(5);
  DDRC &= static_cast<uint8_t>(~kSda);
  PORTC |= kSda;  // ...then released: a stop condition
  _delay_us(5);
  bus_init();
  TWCR = _BV(TWEN);
  ++g_recoveries;
}

}  // namespace

void begin_master() {
  g_is_master = true;
  PORTC |= kSda | kScl;  // internal pull-ups (the boards carry external ones)
  bus_init();
  TWCR = _BV(TWEN);
}

bool queue(uint8_t address, const uint8_t* bytes, uint8_t length) {
  const uint8_t next = static_cast<uint8_t>((g_queue_head + 1u) % kQueueDepth);
  if (length == 0u || length > kMaxMessage || next == g_queue_tail) {
    return false;
  }
  memcpy(g_queue[g_queue_head], bytes, length);
  g_queue_length[g_queue_head] = length;
  g_queue_address[g_queue_head] = address;
  g_queue_head = next;
  return true;
}

uint8_t poll(uint32_t now_us) {
  const uint8_t state = g_state;
  if (state == 2u || state == 3u) {
    if (state == 3u) {
      ++g_failed;
    }
    g_queue_tail = static_cast<uint8_t>((g_queue_tail + 1u) % kQueueDepth);
    g_state = 0;
  } else if (state == 1u && now_us - g_started_us > kHangTimeoutUs) {
    // A slave stretches the clock forever or holds SDA: give up on this message.
    g_state = 0;
    recover_bus();
    ++g_failed;
    g_queue_tail = static_cast<uint8_t>((g_queue_tail + 1u) % kQueueDepth);
  }
  if (g_state == 0u && g_queue_tail != g_queue_head) {
    if ((TWCR & _BV(TWSTO)) == 0u) {  // the previous stop has gone out
      g_sent = 0;
      g_started_us = now_us;
      g_state = 1;
      TWCR = kRun | _BV(TWSTA);
    } else if (now_us - g_started_us > kHangTimeoutUs) {
      recover_bus();  // the stop never completed: SCL is held
    }
  }
  const uint8_t failed = g_failed;
  g_failed = 0;
  return failed;
}

uint16_t recoveries() { return g_recoveries; }

void begin_slave(uint8_t address) {
  g_is_master = false;
  PORTC |= kSda | kScl;
  bus_init();
  TWAR = static_cast<uint8_t>(address << 1);
  TWCR = _BV(TWEN) | _BV(TWEA) | _BV(TWIE);
}

uint8_t next_message(uint8_t* bytes) {
  const uint8_t tail = g_message_tail;
  if (tail == g_message_head) {
    return 0;
  }
  const uint8_t length = g_message_length[tail];
  memcpy(bytes, g_messages[tail], length);
  g_message_tail = static_cast<uint8_t>((tail + 1u) % kSlots);
  return length;
}

uint16_t dropped_messages() {
  uint16_t dropped;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { dropped = g_dropped; }
  return dropped;
}

}  // namespace twi
}  // namespace hm

// One short step per bus event; nothing here waits for the bus.
ISR(TWI_vect) {
  using namespace hm::twi;
  const uint8_t status = TWSR & 0xF8u;
  if (g_is_master) {
    const uint8_t slot = g_queue_tail;
    switch (status) {
      case 0x08:  // start sent
      case 0x10:  // repeated start sent
        TWDR = static_cast<uint8_t>(g_queue_address[slot] << 1);
        TWCR = kRun;
        return;
      case 0x18:  // SLA+W acknowledged
      case 0x28:  // data acknowledged
        if (g_sent < g_queue_length[slot]) {
          TWDR = g_queue[slot][g_sent++];
          TWCR = kRun;
          return;
        }
        g_state = 2;
        break;
      case 0x38:  // arbitration lost: release the bus
        g_state = 3;
        TWCR = _BV(TWINT) | _BV(TWEN);
        return;
      default:  // 0x20 / 0x30 not acknowledged, 0x00 bus error
        g_state = 3;
        break;
    }
    TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO);  // request the stop; do not wait for it
    return;
  }
  switch (status) {
    case 0x60:  // own SLA+W
    case 0x68: {
      const uint8_t next = static_cast<uint8_t>((g_message_head + 1u) % kSlots);
      g_slot = next == g_message_tail ? kSlots : g_message_head;  // full: drop it
      g_receiving = 0;
      break;
    }
    case 0x80:  // data, acknowledged
      if (g_receiving <= kMaxMessage) {
        g_messages[g_slot][g_receiving++] = TWDR;
      }
      break;
    case 0xA0: {  // stop or repeated start: the message is complete
      const uint8_t length = g_receiving;
      if (g_slot == kSlots || length == 0u || length > kMaxMessage) {
        ++g_dropped;
      } else {
        g_message_length[g_slot] = length;
        g_message_head = static_cast<uint8_t>((g_slot + 1u) % kSlots);
      }
      g_receiving = 0;
      break;
    }
    case 0x00:  // bus error: release the lines
      TWCR = kSlaveRun | _BV(TWSTO);
      return;
    default:
      break;
  }
  TWCR = kSlaveRun;
}
