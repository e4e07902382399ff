// Timer1 servo pulse generator; see servo_timer.h.
#include "servo_timer.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

namespace hm {

namespace {

const uint16_t kTicksPerUs = 2;                     // 16 MHz / prescaler 8
const uint16_t kFrameTicks = 20000u * kTicksPerUs;  // 20 ms frame (50 Hz)
const uint16_t kEarlyTicks = kServoWakeEarlyUs * kTicksPerUs;
const uint16_t kLimpSlotTicks = 300u * kTicksPerUs;  // a limp servo's (empty) slot

// Pins 8..11 are PB0..PB3, A0..A3 are PC0..PC3 on the ATmega328P.
volatile uint8_t* const kPorts[kServoCount] = {&PORTB, &PORTB, &PORTB, &PORTB,
                                               &PORTC, &PORTC, &PORTC, &PORTC};
const uint8_t kMasks[kServoCount] = {_BV(0), _BV(1), _BV(2), _BV(3),
                                     _BV(0), _BV(1), _BV(2), _BV(3)};

volatile uint16_t g_ticks[kServoCount];
volatile uint8_t g_on[kServoCount];        // pin mask to raise, 0 when limp
volatile uint8_t g_channel = kServoCount;  // kServoCount: the gap after the last pulse
volatile uint16_t g_frame_start = 0;
volatile uint16_t g_edge = 0;  // timer count of the next edge

}  // namespace

void servos_begin(uint16_t initial_us) {
  for (uint8_t i = 0; i < kServoCount; ++i) {
    g_ticks[i] = static_cast<uint16_t>(initial_us * kTicksPerUs);
    g_on[i] = kMasks[i];
  }
  DDRB |= 0x0F;
  DDRC |= 0x0F;
  PORTB &= static_cast<uint8_t>(~0x0F);
  PORTC &= static_cast<uint8_t>(~0x0F);
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    TCCR1A = 0;          // normal mode: TCNT1 runs freely over 16 bits
    TCCR1B = _BV(CS11);  // prescaler 8
    g_channel = kServoCount;
    g_edge = static_cast<uint16_t>(TCNT1 + 200u);
    OCR1A = static_cast<uint16_t>(g_edge - kEarlyTicks);
    TIFR1 = _BV(OCF1A);
    TIMSK1 = _BV(OCIE1A);
  }
}

void servo_set_pulse_us(uint8_t index, uint16_t pulse_us) {
  if (index >= kServoCount) {
    return;
  }
  const uint16_t ticks =
      pulse_us == 0u ? kLimpSlotTicks : static_cast<uint16_t>(pulse_us * kTicksPerUs);
  const uint8_t on = pulse_us == 0u ? 0u : kMasks[index];
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    g_ticks[index] = ticks;
    g_on[index] = on;
  }
}

}  // namespace hm

// Fires kServoWakeEarlyUs before the edge, looks everything up, waits for the exact
// timer count, then ends the running pulse and starts the next one in two back-to-back
// port writes. The next edge is scheduled from this edge's count (not from when the
// interrupt ran), so latency never accumulates and never moves an edge as long as it
// stays below kServoWakeEarlyUs.
ISR(TIMER1_COMPA_vect) {
  const uint8_t channel = hm::g_channel;
  const uint8_t next = channel < hm::kServoCount ? static_cast<uint8_t>(channel + 1u) : 0u;
  volatile uint8_t* const low_port = channel < hm::kServoCount ? hm::kPorts[channel] : &GPIOR0;
  const uint8_t low_mask = channel < hm::kServoCount ? hm::kMasks[channel] : 0u;
  volatile uint8_t* const high_port = next < hm::kServoCount ? hm::kPorts[next] : &GPIOR0;
  const uint8_t high_mask = next < hm::kServoCount ? hm::g_on[next] : 0u;
  const uint16_t edge = hm::g_edge;
  while (static_cast<int16_t>(TCNT1 - edge) < 0) {
    // a few microseconds: the edge is exact to the timer tick
  }
  *low_port &= static_cast<uint8_t>(~low_mask);
  *high_port |= high_mask;
  if (channel >= hm::kServoCount) {
    hm::g_frame_start = edge;
  }
  const uint16_t following =
      next < hm::kServoCount ? static_cast<uint16_t>(edge + hm::g_ticks[next])
                             : static_cast<uint16_t>(hm::g_frame_start + hm::kFrameTicks);
  hm::g_edge = following;
  OCR1A = static_cast<uint16_t>(following - hm::kEarlyTicks);
  hm::g_channel = next;
}
