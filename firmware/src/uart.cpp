// UART0 driver; see uart.h.
#include "uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

namespace hm {
namespace uart {

namespace {

const uint8_t kRxSize = 64;   // power of two
const uint8_t kTxSize = 128;  // power of two: a whole status line fits

volatile uint8_t g_rx[kRxSize];
volatile uint8_t g_rx_head = 0;  // written by the interrupt
volatile uint8_t g_rx_tail = 0;  // written by the loop
volatile uint8_t g_tx[kTxSize];
volatile uint8_t g_tx_head = 0;  // written by the loop
volatile uint8_t g_tx_tail = 0;  // written by the interrupt
volatile uint16_t g_framing = 0;
volatile uint16_t g_overrun = 0;
volatile uint16_t g_dropped = 0;

}  // namespace

void begin() {
  UCSR0A = _BV(U2X0);  // before UBRR0: simavr derives its byte time when UBRR0 is written
  UBRR0 = kUbrr;
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

int16_t read() {
  const uint8_t tail = g_rx_tail;
  if (tail == g_rx_head) {
    return -1;
  }
  const uint8_t byte = g_rx[tail];
  g_rx_tail = static_cast<uint8_t>((tail + 1u) & (kRxSize - 1u));
  return byte;
}

void write(const uint8_t* bytes, uint8_t length) {
  for (uint8_t i = 0; i < length; ++i) {
    const uint8_t next = static_cast<uint8_t>((g_tx_head + 1u) & (kTxSize - 1u));
    while (next == g_tx_tail) {
      // full: the interrupt drains it (interrupts are on in the loop)
    }
    g_tx[g_tx_head] = bytes[i];
    g_tx_head = next;
    UCSR0B |= _BV(UDRIE0);
  }
}

void print(const char* text) {
  uint8_t length = 0;
  while (text[length] != '\0') {
    ++length;
  }
  write(reinterpret_cast<const uint8_t*>(text), length);
}

void take_errors(uint16_t& framing, uint16_t& overrun, uint16_t& dropped) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    framing = g_framing;
    overrun = g_overrun;
    dropped = g_dropped;
    g_framing = 0;
    g_overrun = 0;
    g_dropped = 0;
  }
}

}  // namespace uart
}  // namespace hm

// Status before data: FE0 and DOR0 describe the byte at the head of the FIFO.
ISR(USART_RX_vect) {
  const uint8_t status = UCSR0A;
  const uint8_t byte = UDR0;
  if ((status & _BV(FE0)) != 0u) {
    ++hm::uart::g_framing;  // no stop bit: noise, not data
    return;
  }
  if ((status & _BV(DOR0)) != 0u) {
    ++hm::uart::g_overrun;
  }
  const uint8_t head = hm::uart::g_rx_head;
  const uint8_t next = static_cast<uint8_t>((head + 1u) & (hm::uart::kRxSize - 1u));
  if (next == hm::uart::g_rx_tail) {
    ++hm::uart::g_dropped;
    return;
  }
  hm::uart::g_rx[head] = byte;
  hm::uart::g_rx_head = next;
}

ISR(USART_UDRE_vect) {
  const uint8_t tail = hm::uart::g_tx_tail;
  if (tail == hm::uart::g_tx_head) {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
    return;
  }
  UDR0 = hm::uart::g_tx[tail];
  hm::uart::g_tx_tail = static_cast<uint8_t>((tail + 1u) & (hm::uart::kTxSize - 1u));
}
