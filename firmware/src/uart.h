// UART0 driver: 57600 baud 8N1 with U2X, interrupt-driven receive and transmit rings.
//
// Replaces the Arduino core's HardwareSerial, which turns U2X off at 57600 baud
// (+2.12 % baud error) and drops framing and overrun errors without counting them.
#ifndef HORMODULAR_UART_H
#define HORMODULAR_UART_H

#include <stdint.h>

namespace hm {
namespace uart {

const uint16_t kUbrr = 34;  // U2X: 16 MHz / (8 * (34 + 1)) = 57,143 baud, -0.79 %

void begin();
// Next received byte, or -1 when none is waiting.
int16_t read();
// Queue bytes for sending; waits (interrupts on) while the transmit ring is full.
void write(const uint8_t* bytes, uint8_t length);
void print(const char* text);
// Errors since the previous call: framing (byte dropped), overrun (bytes lost in the
// receiver) and bytes dropped because the receive ring was full.
void take_errors(uint16_t& framing, uint16_t& overrun, uint16_t& dropped);

}  // namespace uart
}  // namespace hm

#endif  // HORMODULAR_UART_H
