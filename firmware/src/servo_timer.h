// Eight hobby-servo outputs driven from Timer1 (Debian's Arduino core ships no Servo
// library). Pulses are generated one after the other in a 20 ms (50 Hz) frame, like
// the Arduino Servo library does, on pins 8, 9, 10, 11, A0, A1, A2, A3.
#ifndef HORMODULAR_SERVO_TIMER_H
#define HORMODULAR_SERVO_TIMER_H

#include <stdint.h>

namespace hm {

const uint8_t kServoCount = 8;
// The compare interrupt fires this long before each edge and waits for the exact
// timer count, so another interrupt that delays it by less than this moves no edge.
const uint16_t kServoWakeEarlyUs = 16;

// Configure the pins and Timer1 (prescaler 8: 0.5 us per tick) and start pulsing;
// every servo starts at `initial_us`.
void servos_begin(uint16_t initial_us);

// Pulse width of one servo from the next frame on (atomic with respect to the timer);
// 0 sends no pulse at all (the servo goes limp), keeping the slot's timing.
void servo_set_pulse_us(uint8_t index, uint16_t pulse_us);

}  // namespace hm

#endif  // HORMODULAR_SERVO_TIMER_H
