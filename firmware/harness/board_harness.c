/*
 * board_harness: run the hormodular board firmware in simavr without hardware.
 *
 *   board_harness --elf MASTER.elf --pulses FILE [--slave-elf SLAVE.elf] [--no-i2c-device]
 *                 [--eeprom FILE] [--slave-eeprom FILE] [--fast] [--text] [--trace-i2c]
 *
 * - UART0 of the (master) board is bridged to a pseudo-terminal, paced at 57600 baud
 *   8N1 like a real line; with --slave-elf the slave board gets a pty of its own.
 *   As strict as the chip: no XON/XOFF (the line has no flow control), a 2-byte
 *   receive FIFO (a byte arriving while two wait unread is lost and sets DOR0), and
 *   EEPROM writes that keep EEPE set for 3.3 ms (simavr finishes them at once).
 *   MCUSR starts with PORF set, as after a power-on.
 * - Every servo pin (8, 9, 10, 11, A0..A3) is watched; each complete pulse is written
 *   to FILE as a JSON line {"t_us": rising edge, "pin": "9", "pulse_us": width}.
 *   Slave pins are named "slave:8" ... The LED (pin 13) writes {"t_us", "pin": "13",
 *   "level"} lines, I2C writes seen on the bus {"t_us", "i2c_addr", "bytes": [...]}.
 * - I2C: with --slave-elf the two emulated boards share the bus; without it a recording
 *   device at address 2 acknowledges the master's relays (--no-i2c-device: nobody does).
 *   --i2c-stretch-us US: the device stretches the clock by US before every byte
 *   completes; --i2c-hang-after N: after N transactions it holds SCL low (the master
 *   never completes a byte) until the master clocks SCL nine times by hand (bus
 *   recovery), which the harness reports as {"t_us", "i2c_recovered": clocks}.
 * - The simulation is paced to wall-clock time (--fast: as fast as possible).
 * - --eeprom FILE: the master's EEPROM is read from FILE at start (if it exists) and
 *   written back at exit, so a saved autonomous gait survives a restart
 *   (--slave-eeprom FILE: the same for the slave board).
 * - --stats FILE: instrumented run; at exit FILE gets, per board, every interrupt
 *   handler's count and longest/mean length, the longest span with interrupts off
 *   (global I flag clear, handlers included), the lowest stack pointer and the share
 *   of cycles spent in interrupt handlers (JSON).
 * - --framing-error-every N: every N-th byte sent to the master arrives without its
 *   stop bit (the UART flags a framing error, FE0).
 * - --hang-at-us T: at emulated time T the master's main loop hangs (the CPU is sent to
 *   an endless jump at the end of flash with interrupts still on): the firmware's
 *   watchdog must reset it.
 * - When ready it prints one line {"port": "/dev/pts/N", "pulses": FILE} (plus
 *   "slave_port") on stdout (--text: a sentence) and runs until SIGINT/SIGTERM.
 *
 * Written here rather than using simavr's uart_pty part because that part feeds the
 * UART from its own thread without locking; this harness stays single-threaded.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <avr_eeprom.h>
#include <avr_ioport.h>
#include <avr_twi.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_irq.h>

#define SERVO_COUNT 8
#define BAUD 57600u
#define BITS_PER_BYTE 10u
#define SLAVE_ADDRESS 2u
#define OUT_BUFFER 4096
#define SERVICE_CYCLES 1600u /* 0.1 ms at 16 MHz */

static volatile sig_atomic_t g_stop = 0;
static FILE* g_events = NULL;
static int g_trace_i2c = 0;


static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

/* simavr's messages go to stderr so stdout carries only the ready line. */
static void quiet_logger(avr_t* avr, const int level, const char* format, va_list ap) {
  (void)avr;
  if (level <= LOG_WARNING) {
    vfprintf(stderr, format, ap);
  }
}

/* ---- UART <-> pty --------------------------------------------------------------- */

typedef struct {
  avr_t* avr;
  int master_fd;
  int slave_fd; /* kept open so output is buffered before a client connects */
  char name[128];
  const char* prefix; /* "" for the master, "slave:" for the slave board */
  uint64_t cycles_per_byte;
  uint8_t out[OUT_BUFFER];
  size_t out_len;
  avr_irq_t* input;
  avr_uart_t* uart;
  unsigned long overruns; /* bytes the 2-byte FIFO lost */
  unsigned long framing_every; /* 0: never */
  unsigned long received;
  int registers_reported;
} uart_bridge_t;

/* I/O addresses (data space) of the ATmega328P registers the harness reports. */
#define REG_UCSR0A 0xC0
#define REG_UCSR0B 0xC1
#define REG_UCSR0C 0xC2
#define REG_UBRR0L 0xC4
#define REG_UBRR0H 0xC5
#define REG_WDTCSR 0x60
#define REG_MCUSR 0x54
#define PORF_MASK 0x01

/* The line settings the firmware programmed, read from the chip's registers when it
 * sends its first byte: {"t_us", "registers": {"UBRR0", "UCSR0A", ...}}. */
static void report_registers(avr_t* avr, const char* prefix);

static void uart_output_hook(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  uart_bridge_t* b = (uart_bridge_t*)param;
  if (!b->registers_reported) {
    b->registers_reported = 1;
    report_registers(b->avr, b->prefix);
  }
  if (b->out_len < OUT_BUFFER) {
    b->out[b->out_len++] = (uint8_t)value;
  }
}

/* simavr's UART buffers 64 received bytes and shows each one byte time after it was
 * handed over; the chip holds 2 complete bytes in UDR0. A byte arriving while 2 wait
 * unread plus the one simavr is still "shifting in" is lost, as on the chip. */
#define CHIP_RX_FIFO 2u
#define SIMAVR_PENDING 1u
#define DOR0_MASK 0x08

static avr_uart_t* find_uart(avr_t* avr) {
  for (avr_io_t* io = avr->io_port; io; io = io->next) {
    if (io->kind && !strcmp(io->kind, "uart")) {
      return (avr_uart_t*)io;
    }
  }
  return NULL;
}

static unsigned unread_bytes(avr_uart_t* uart) {
  return (unsigned)((uart->input.write - uart->input.read) & (uart_fifo_fifo_size - 1u));
}

static avr_cycle_count_t uart_rx_timer(avr_t* avr, avr_cycle_count_t when, void* param);

static int uart_bridge_init(uart_bridge_t* b, avr_t* avr, const char* prefix) {
  memset(b, 0, sizeof(*b));
  b->avr = avr;
  b->prefix = prefix;
  b->uart = find_uart(avr);
  b->cycles_per_byte = (uint64_t)avr->frequency * BITS_PER_BYTE / BAUD;
  if (openpty(&b->master_fd, &b->slave_fd, b->name, NULL, NULL) < 0) {
    fprintf(stderr, "board_harness: openpty: %s\n", strerror(errno));
    return -1;
  }
  struct termios tio;
  tcgetattr(b->slave_fd, &tio);
  cfmakeraw(&tio);
  tcsetattr(b->slave_fd, TCSANOW, &tio);
  fcntl(b->master_fd, F_SETFL, fcntl(b->master_fd, F_GETFL) | O_NONBLOCK);

  uint32_t flags = 0;
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~AVR_UART_FLAG_STDIO;
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          uart_output_hook, b);
  b->input = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_cycle_timer_register(avr, b->cycles_per_byte, uart_rx_timer, b);
  return 0;
}

/* Move the board's output to the pty (input: uart_rx_timer). */
static void uart_bridge_service(uart_bridge_t* b) {
  /* A reset of the board (its watchdog) cancels every cycle timer: restart the line. */
  if (!avr_cycle_timer_status(b->avr, uart_rx_timer, b)) {
    avr_cycle_timer_register(b->avr, b->cycles_per_byte, uart_rx_timer, b);
    b->registers_reported = 0; /* report the settings of the new boot too */
  }
  if (b->out_len > 0) {
    ssize_t written = write(b->master_fd, b->out, b->out_len);
    if (written > 0) {
      memmove(b->out, b->out + written, b->out_len - (size_t)written);
      b->out_len -= (size_t)written;
    } else if (written < 0 && errno != EAGAIN && errno != EINTR) {
      b->out_len = 0; /* nobody can take it: drop like an unplugged cable */
    }
  }
}

/* One byte per byte time, on the exact cycle (a cycle timer, not the 0.1 ms service
 * loop, which would bunch bytes closer than the line can), whether or not the
 * firmware keeps up (no flow control). */
static avr_cycle_count_t uart_rx_timer(avr_t* avr, avr_cycle_count_t when, void* param) {
  uart_bridge_t* b = (uart_bridge_t*)param;
  uint8_t byte;
  if (read(b->master_fd, &byte, 1) == 1) {
    if (b->uart) {
      /* simavr paces its receiver at the firmware's own baud; the chip takes bytes at
       * the sender's rate (it resynchronises on every start bit). */
      b->uart->cycles_per_byte = b->cycles_per_byte;
    }
    if (b->uart && unread_bytes(b->uart) >= CHIP_RX_FIFO + SIMAVR_PENDING) {
      avr->data[REG_UCSR0A] |= DOR0_MASK; /* overrun: the new byte is lost */
      ++b->overruns;
    } else {
      const int broken = b->framing_every && ++b->received % b->framing_every == 0;
      avr_raise_irq(b->input, broken ? (uint32_t)byte | UART_INPUT_FE : byte);
    }
  }
  return when + b->cycles_per_byte;
}

/* ---- servo pulses and LED ------------------------------------------------------- */

typedef struct {
  avr_t* avr;
  const char* prefix;
  char name[24];
  int is_led;
  int level;
  uint64_t rise_cycle;
} pin_watch_t;

static uint64_t cycles_to_us(avr_t* avr, uint64_t cycles) {
  return cycles * 1000000ull / avr->frequency;
}

static void pin_hook(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  pin_watch_t* w = (pin_watch_t*)param;
  const int level = value ? 1 : 0;
  if (level == w->level) {
    return;
  }
  w->level = level;
  const uint64_t now = w->avr->cycle;
  if (w->is_led) {
    fprintf(g_events, "{\"t_us\": %llu, \"pin\": \"%s\", \"level\": %d}\n",
            (unsigned long long)cycles_to_us(w->avr, now), w->name, level);
    return;
  }
  if (level) {
    w->rise_cycle = now;
  } else if (w->rise_cycle != 0) {
    const uint64_t width_cycles = now - w->rise_cycle;
    const uint64_t width_us = (width_cycles * 1000000ull + w->avr->frequency / 2) /
                              w->avr->frequency;
    fprintf(g_events, "{\"t_us\": %llu, \"pin\": \"%s\", \"pulse_us\": %llu}\n",
            (unsigned long long)cycles_to_us(w->avr, w->rise_cycle), w->name,
            (unsigned long long)width_us);
  }
}

static const char* kServoPinNames[SERVO_COUNT] = {"8", "9", "10", "11", "A0", "A1", "A2", "A3"};
static const char kServoPorts[SERVO_COUNT] = {'B', 'B', 'B', 'B', 'C', 'C', 'C', 'C'};
static const int kServoBits[SERVO_COUNT] = {0, 1, 2, 3, 0, 1, 2, 3};

static void watch_pins(avr_t* avr, pin_watch_t* watches, const char* prefix) {
  for (int i = 0; i <= SERVO_COUNT; ++i) {
    pin_watch_t* w = &watches[i];
    memset(w, 0, sizeof(*w));
    w->avr = avr;
    w->is_led = i == SERVO_COUNT;
    char port = w->is_led ? 'B' : kServoPorts[i];
    int bit = w->is_led ? 5 : kServoBits[i];
    snprintf(w->name, sizeof(w->name), "%s%s", prefix, w->is_led ? "13" : kServoPinNames[i]);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit), pin_hook, w);
  }
}

static void report_registers(avr_t* avr, const char* prefix) {
  const uint8_t* d = avr->data;
  fprintf(g_events,
          "{\"t_us\": %llu, \"board\": \"%s\", \"registers\": {\"UBRR0\": %u, "
          "\"UCSR0A\": %u, \"UCSR0B\": %u, \"UCSR0C\": %u, \"WDTCSR\": %u}}\n",
          (unsigned long long)cycles_to_us(avr, avr->cycle), prefix[0] ? "slave" : "master",
          (unsigned)(d[REG_UBRR0L] | (d[REG_UBRR0H] << 8)), d[REG_UCSR0A], d[REG_UCSR0B],
          d[REG_UCSR0C], d[REG_WDTCSR]);
}

/* ---- I2C ------------------------------------------------------------------------ */

typedef struct {
  avr_t* master;
  avr_t* slave;       /* NULL: recording device, or nobody with --no-i2c-device */
  int device_present; /* acknowledge address SLAVE_ADDRESS */
  int selected;
  uint8_t bytes[64];
  size_t length;
  avr_irq_t* master_in;
  /* Events for the slave board's TWI: (status << 8) | data. */
  uint32_t queue[128];
  size_t queue_head, queue_len;
  uint64_t next_delivery;
  avr_int_vector_t* slave_vector;
  int event_in_service;
  /* misbehaving device (recording device only) */
  uint64_t stretch_cycles;
  long hang_after; /* -1: never */
  long transactions;
  int hold_pending; /* the next TWI state timer is to be held back */
  int holding;      /* SCL held low: the master's TWI never completes */
  int scl_level;
  int recovery_clocks;
  void* twi; /* the master's TWI module, the param of its state timer */
  avr_int_vector_t* master_vector;
  uint8_t held_status;
} i2c_bus_t;

/* The slave side of the bus is played by this harness, not by simavr's TWI model:
 * simavr 1.6 never reports "own SLA+W received" (0x60) nor "STOP received" (0xA0) to
 * a slave, so Arduino's Wire slave never delivers a message. Here each bus event sets
 * the slave's TWSR/TWDR and raises its TWI interrupt, like the hardware does, and the
 * next event waits until the firmware's handler has run. Master-side TWI is simavr's. */
#define TWI_VECTOR_NUMBER 24 /* ATmega328P TWI_vect */
#define REG_TWSR 0xB9
#define REG_TWDR 0xBB
#define REG_TWCR 0xBC
#define TWINT_MASK 0x80
#define TWIE_MASK 0x01
#define STATUS_SLA_W_ACK 0x60
#define STATUS_DATA_ACK 0x80
#define STATUS_STOP 0xA0
#define SLAVE_EVENT_GAP_CYCLES 400u

static void i2c_queue_for_slave(i2c_bus_t* bus, uint8_t status, uint8_t data) {
  if (bus->queue_len < sizeof(bus->queue) / sizeof(bus->queue[0])) {
    bus->queue[(bus->queue_head + bus->queue_len) % 128u] = ((uint32_t)status << 8) | data;
    ++bus->queue_len;
  }
}

static int vector_running(avr_t* avr, avr_int_vector_t* vector) {
  for (int i = 0; i < avr->interrupts.running_ptr; ++i) {
    if (avr->interrupts.running[i] == vector) {
      return 1;
    }
  }
  return 0;
}

static void i2c_deliver(i2c_bus_t* bus) {
  avr_t* slave = bus->slave;
  avr_int_vector_t* vector = bus->slave_vector;
  if (!vector) {
    return;
  }
  if (bus->event_in_service) {
    /* Wait until the firmware's TWI handler has run and returned. It answered by
     * writing TWCR with TWINT set, which on the chip clears TWINT; simavr 1.6 keeps
     * the (sticky) flag, so clear it here as the hardware would. */
    if (vector->pending || vector_running(slave, vector)) {
      return;
    }
    slave->data[REG_TWCR] &= (uint8_t)~TWINT_MASK;
    bus->event_in_service = 0;
    bus->next_delivery = slave->cycle + SLAVE_EVENT_GAP_CYCLES;
  }
  if (bus->queue_len == 0 || slave->cycle < bus->next_delivery) {
    return;
  }
  if (!(slave->data[REG_TWCR] & TWIE_MASK)) {
    return; /* the slave's TWI is not enabled (yet) */
  }
  const uint32_t event = bus->queue[bus->queue_head];
  bus->queue_head = (bus->queue_head + 1u) % 128u;
  --bus->queue_len;
  slave->data[REG_TWSR] = (uint8_t)((slave->data[REG_TWSR] & 0x03u) | (event >> 8));
  slave->data[REG_TWDR] = (uint8_t)(event & 0xFFu);
  if (g_trace_i2c) {
    fprintf(stderr, "i2c slave event status %02x data %02x\n", (unsigned)(event >> 8),
            (unsigned)(event & 0xFFu));
  }
  avr_raise_interrupt(slave, vector);
  bus->event_in_service = 1;
}

/* One JSON line per I2C write transaction seen on the bus. */
static void i2c_flush(i2c_bus_t* bus) {
  if (!bus->selected) {
    return;
  }
  fprintf(g_events, "{\"t_us\": %llu, \"i2c_addr\": %u, \"bytes\": [",
          (unsigned long long)cycles_to_us(bus->master, bus->master->cycle), SLAVE_ADDRESS);
  for (size_t i = 0; i < bus->length; ++i) {
    fprintf(g_events, "%s%u", i ? ", " : "", bus->bytes[i]);
  }
  fprintf(g_events, "]}\n");
  bus->selected = 0;
  bus->length = 0;
}

/* Messages the master's TWI puts on the bus. The addressed device must acknowledge
 * synchronously (simavr evaluates the ACK right after raising the message). */
static void i2c_master_hook(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  i2c_bus_t* bus = (i2c_bus_t*)param;
  avr_twi_msg_irq_t v;
  v.u.v = value;
  const uint8_t msg = v.u.twi.msg;
  if (g_trace_i2c) {
    fprintf(stderr, "i2c master msg %02x addr %02x data %02x\n", msg, v.u.twi.addr,
            v.u.twi.data);
  }
  if (msg & TWI_COND_STOP) {
    if (bus->slave && bus->selected) {
      i2c_queue_for_slave(bus, STATUS_STOP, 0);
    }
    i2c_flush(bus);
  }
  if (msg & TWI_COND_START) {
    i2c_flush(bus);
    const uint8_t address = v.u.twi.addr >> 1;
    const int is_write = (v.u.twi.addr & 1u) == 0u;
    if (!bus->slave && bus->device_present && bus->hang_after >= 0 &&
        bus->transactions++ >= bus->hang_after) {
      bus->holding = 1; /* SCL held from the address byte on: no ACK, no TWINT */
      bus->recovery_clocks = 0;
      bus->hold_pending = 1;
      return;
    }
    if (bus->holding) {
      bus->hold_pending = 1;
      return;
    }
    if (address == SLAVE_ADDRESS && is_write && (bus->device_present || bus->slave)) {
      bus->hold_pending = bus->stretch_cycles > 0;
      bus->selected = 1;
      bus->length = 0;
      avr_raise_irq(bus->master_in, avr_twi_irq_msg(TWI_COND_ACK, v.u.twi.addr, 1));
      if (bus->slave) {
        i2c_queue_for_slave(bus, STATUS_SLA_W_ACK, 0);
      }
    }
  }
  if ((msg & TWI_COND_WRITE) && bus->selected) {
    bus->hold_pending = bus->stretch_cycles > 0;
    if (bus->length < sizeof(bus->bytes)) {
      bus->bytes[bus->length++] = v.u.twi.data;
    }
    avr_raise_irq(bus->master_in, avr_twi_irq_msg(TWI_COND_ACK, v.u.twi.addr, 1));
    if (bus->slave) {
      i2c_queue_for_slave(bus, STATUS_DATA_ACK, v.u.twi.data);
    }
  }
}

static avr_cycle_count_t i2c_release(avr_t* avr, avr_cycle_count_t when, void* param) {
  (void)when;
  i2c_bus_t* bus = (i2c_bus_t*)param;
  avr->data[REG_TWSR] = bus->held_status;
  avr_raise_interrupt(avr, bus->master_vector);
  return 0;
}

/* Hold back (or delay) the master TWI's pending state change: the byte does not
 * complete while the device stretches or holds SCL. Called after each master step. */
static void i2c_apply_hold(i2c_bus_t* bus) {
  if (!bus->hold_pending || !bus->twi) {
    return;
  }
  bus->hold_pending = 0;
  avr_t* avr = bus->master;
  for (avr_cycle_timer_slot_t* slot = avr->cycle_timers.timer; slot; slot = slot->next) {
    if (slot->param != bus->twi) {
      continue;
    }
    avr_cycle_timer_t timer = slot->timer;
    const avr_cycle_count_t when = slot->when;
    avr_cycle_timer_cancel(avr, timer, bus->twi);
    if (!bus->holding) { /* stretch: complete later */
      const avr_cycle_count_t now = avr->cycle;
      avr_cycle_timer_register(avr, (when > now ? when - now : 0) + bus->stretch_cycles, timer,
                               bus->twi);
    }
    return;
  }
  /* simavr completes some steps at once (a data byte written before TWINT is cleared
   * is "sent" with no delay): take the new state back before the CPU sees it. */
  avr_int_vector_t* vector = bus->master_vector;
  if (!vector) {
    return;
  }
  bus->held_status = avr->data[REG_TWSR];
  avr_clear_interrupt(avr, vector);
  avr->data[REG_TWSR] = (uint8_t)((bus->held_status & 0x03u) | 0xF8u);
  if (!bus->holding) {
    avr_cycle_timer_register(avr, bus->stretch_cycles, i2c_release, bus);
  }
}

/* SCL (PC5) as the master drives it by hand while its TWI is off: nine clocks free us. */
static void i2c_scl_hook(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  i2c_bus_t* bus = (i2c_bus_t*)param;
  const int level = value ? 1 : 0;
  if (bus->holding && bus->scl_level && !level && !(bus->master->data[REG_TWCR] & 0x04)) {
    if (++bus->recovery_clocks == 9) {
      bus->holding = 0;
      bus->hang_after = -1; /* it hangs once */
      fprintf(g_events, "{\"t_us\": %llu, \"i2c_recovered\": %d}\n",
              (unsigned long long)cycles_to_us(bus->master, bus->master->cycle),
              bus->recovery_clocks);
    }
  }
  bus->scl_level = level;
}

static void i2c_trace_hook(struct avr_irq_t* irq, uint32_t value, void* param) {
  fprintf(stderr, "i2c slave %s %08x\n", (const char*)param, value);
  (void)irq;
}

static void i2c_init(i2c_bus_t* bus, avr_t* master, avr_t* slave, int device_present,
                     uint32_t stretch_us, long hang_after) {
  memset(bus, 0, sizeof(*bus));
  bus->master = master;
  bus->slave = slave;
  bus->device_present = device_present;
  bus->stretch_cycles = (uint64_t)stretch_us * (master->frequency / 1000000u);
  bus->hang_after = hang_after;
  bus->scl_level = 1;
  for (avr_io_t* io = master->io_port; io; io = io->next) {
    if (io->kind && !strcmp(io->kind, "twi")) {
      bus->twi = io;
    }
  }
  for (int i = 0; i < master->interrupts.vector_count; ++i) {
    if (master->interrupts.vector[i] &&
        master->interrupts.vector[i]->vector == TWI_VECTOR_NUMBER) {
      bus->master_vector = master->interrupts.vector[i];
    }
  }
  avr_irq_register_notify(avr_io_getirq(master, AVR_IOCTL_IOPORT_GETIRQ('C'), 5), i2c_scl_hook,
                          bus);
  bus->master_in = avr_io_getirq(master, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(master, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT),
                          i2c_master_hook, bus);
  if (slave) {
    for (int i = 0; i < slave->interrupts.vector_count; ++i) {
      if (slave->interrupts.vector[i] &&
          slave->interrupts.vector[i]->vector == TWI_VECTOR_NUMBER) {
        bus->slave_vector = slave->interrupts.vector[i];
      }
    }
    if (g_trace_i2c) {
      avr_irq_register_notify(avr_io_getirq(slave, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT),
                              i2c_trace_hook, "output");
      avr_irq_register_notify(avr_io_getirq(slave, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_STATUS),
                              i2c_trace_hook, "status");
    }
  }
}

/* ---- instrumentation: interrupt handlers, interrupts-off spans, stack --------------- */

#define VECTORS 26 /* ATmega328P */

typedef struct {
  avr_t* avr;
  uint64_t off_since; /* cycle the I flag was cleared, when clear */
  int off;
  uint64_t max_off;
  uint16_t max_off_pc; /* word address where the longest span began */
  uint16_t off_pc;
  uint8_t depth;
  int vector;
  uint64_t isr_since;
  uint64_t isr_count[VECTORS], isr_max[VECTORS], isr_total[VECTORS];
  uint16_t min_sp;
  uint64_t start_cycle;
  int armed;
} stats_t;

static void stats_init(stats_t* st, avr_t* avr) {
  memset(st, 0, sizeof(*st));
  st->avr = avr;
  st->min_sp = 0xFFFF;
  st->vector = -1;
}

/* After every instruction of this board. */
static void stats_step(stats_t* st) {
  avr_t* avr = st->avr;
  const uint64_t now = avr->cycle;
  const int interrupts_on = avr->sreg[S_I] != 0;
  if (!st->armed) {
    /* the reset and setup phase before the first sei is not counted */
    st->armed = interrupts_on;
    st->start_cycle = now;
    return;
  }
  if (!interrupts_on && !st->off) {
    st->off = 1;
    st->off_since = now;
    st->off_pc = (uint16_t)(avr->pc / 2);
  } else if (interrupts_on && st->off) {
    st->off = 0;
    if (now - st->off_since > st->max_off) {
      st->max_off = now - st->off_since;
      st->max_off_pc = st->off_pc;
    }
  }
  const uint8_t depth = avr->interrupts.running_ptr;
  if (depth > st->depth && depth > 0) {
    st->vector = avr->interrupts.running[depth - 1]->vector;
    st->isr_since = now;
  } else if (depth < st->depth && st->vector >= 0 && st->vector < VECTORS) {
    const uint64_t length = now - st->isr_since;
    st->isr_count[st->vector]++;
    st->isr_total[st->vector] += length;
    if (length > st->isr_max[st->vector]) {
      st->isr_max[st->vector] = length;
    }
    st->vector = -1;
  }
  st->depth = depth;
  const uint16_t sp = (uint16_t)(avr->data[R_SPL] | (avr->data[R_SPH] << 8));
  if (sp < st->min_sp && sp >= 0x100) {
    st->min_sp = sp;
  }
}

static void stats_write(FILE* file, const char* name, stats_t* st) {
  uint64_t in_isr = 0;
  fprintf(file, "\"%s\": {\"cycles\": %llu, \"isr\": {", name,
          (unsigned long long)(st->avr->cycle - st->start_cycle));
  int first = 1;
  for (int v = 0; v < VECTORS; ++v) {
    if (!st->isr_count[v]) {
      continue;
    }
    in_isr += st->isr_total[v];
    fprintf(file, "%s\"%d\": {\"count\": %llu, \"max_cycles\": %llu, \"mean_cycles\": %.1f}",
            first ? "" : ", ", v, (unsigned long long)st->isr_count[v],
            (unsigned long long)st->isr_max[v], (double)st->isr_total[v] / st->isr_count[v]);
    first = 0;
  }
  fprintf(file,
          "}, \"isr_cycles\": %llu, \"max_interrupts_off_cycles\": %llu, "
          "\"max_interrupts_off_word_address\": %u, \"min_sp\": %u}",
          (unsigned long long)in_isr, (unsigned long long)st->max_off, st->max_off_pc,
          st->min_sp);
}

/* ---- EEPROM write time ---------------------------------------------------------- */

#define REG_EECR 0x3F
#define EEPE_MASK 0x02
#define EEMPE_MASK 0x04
#define EEPROM_WRITE_US 3300u /* datasheet: 3.3 ms per byte */

typedef struct {
  avr_t* avr;
  int busy;
  uint8_t last;
} eeprom_timing_t;

static avr_cycle_count_t eeprom_done(avr_t* avr, avr_cycle_count_t when, void* param) {
  (void)when;
  eeprom_timing_t* t = (eeprom_timing_t*)param;
  t->busy = 0;
  avr->data[REG_EECR] &= (uint8_t)~EEPE_MASK;
  return 0;
}

/* Runs after simavr's own EECR handler, which writes the byte at once and clears EEPE:
 * keep EEPE set for the chip's write time, so firmware waiting for it waits as long. */
static void eeprom_eecr_hook(avr_t* avr, avr_io_addr_t addr, uint8_t value, void* param) {
  (void)addr;
  eeprom_timing_t* t = (eeprom_timing_t*)param;
  const int starts_write = (value & EEPE_MASK) && (t->last & EEMPE_MASK) && !t->busy;
  t->last = value;
  if (starts_write) {
    t->busy = 1;
    avr_cycle_timer_register_usec(avr, EEPROM_WRITE_US, eeprom_done, t);
  }
  if (t->busy) {
    avr->data[REG_EECR] |= EEPE_MASK;
  }
}

static void eeprom_timing_init(eeprom_timing_t* t, avr_t* avr) {
  memset(t, 0, sizeof(*t));
  t->avr = avr;
  avr_register_io_write(avr, REG_EECR, eeprom_eecr_hook, t);
}

/* ---- EEPROM file: what the board saved survives a "power cycle" (a new run) ------- */

#define EEPROM_BYTES 1024 /* ATmega328P */

static void eeprom_load(avr_t* avr, const char* path) {
  FILE* file = fopen(path, "rb");
  if (!file) {
    return; /* first run: the chip's EEPROM is erased (0xFF) */
  }
  static uint8_t bytes[EEPROM_BYTES];
  const size_t n = fread(bytes, 1, sizeof(bytes), file);
  fclose(file);
  avr_eeprom_desc_t desc = {.ee = bytes, .offset = 0, .size = (uint32_t)n};
  avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &desc);
}

static void eeprom_save(avr_t* avr, const char* path) {
  static uint8_t bytes[EEPROM_BYTES];
  memset(bytes, 0xFF, sizeof(bytes));
  avr_eeprom_desc_t desc = {.ee = bytes, .offset = 0, .size = EEPROM_BYTES};
  /* simavr 1.6 copies the EEPROM but returns -1 for GET even then: ignore the result. */
  (void)avr_ioctl(avr, AVR_IOCTL_EEPROM_GET, &desc);
  FILE* file = fopen(path, "wb");
  if (file) {
    fwrite(desc.ee, 1, desc.size, file);
    fclose(file);
  }
}

/* ---- main ----------------------------------------------------------------------- */

static avr_t* load_board(const char* path) {
  elf_firmware_t firmware;
  memset(&firmware, 0, sizeof(firmware));
  if (elf_read_firmware(path, &firmware) != 0) {
    fprintf(stderr, "board_harness: cannot read %s\n", path);
    return NULL;
  }
  const char* mcu = firmware.mmcu[0] ? firmware.mmcu : "atmega328p";
  avr_t* avr = avr_make_mcu_by_name(mcu);
  if (!avr) {
    fprintf(stderr, "board_harness: unknown mcu %s\n", mcu);
    return NULL;
  }
  avr_init(avr);
  avr->log = LOG_WARNING;
  if (firmware.frequency == 0) {
    firmware.frequency = 16000000;
  }
  avr_load_firmware(avr, &firmware);
  avr->data[REG_MCUSR] = PORF_MASK; /* a power-on reset */
  return avr;
}

static uint64_t wall_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000ull + (uint64_t)ts.tv_nsec / 1000ull;
}

static void usage(void) {
  fprintf(stderr,
          "usage: board_harness --elf MASTER.elf --pulses FILE [--slave-elf SLAVE.elf]\n"
          "                     [--no-i2c-device] [--eeprom FILE] [--slave-eeprom FILE]\n"
          "                     [--fast] [--text] [--stats FILE]\n"
          "                     [--i2c-stretch-us US] [--i2c-hang-after N] [--hang-at-us T]\n"
          "                     [--framing-error-every N]\n"
          "                     [--trace-i2c]\n");
}

int main(int argc, char** argv) {
  const char* elf = NULL;
  const char* slave_elf = NULL;
  const char* pulses = NULL;
  int device_present = 1;
  int realtime = 1;
  int text = 0;
  const char* eeprom = NULL;
  const char* slave_eeprom = NULL;
  const char* stats_path = NULL;
  uint32_t stretch_us = 0;
  uint64_t hang_at_us = 0;
  unsigned long framing_every = 0;
  long hang_after = -1;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--elf") && i + 1 < argc) {
      elf = argv[++i];
    } else if (!strcmp(argv[i], "--slave-elf") && i + 1 < argc) {
      slave_elf = argv[++i];
    } else if (!strcmp(argv[i], "--pulses") && i + 1 < argc) {
      pulses = argv[++i];
    } else if (!strcmp(argv[i], "--no-i2c-device")) {
      device_present = 0;
    } else if (!strcmp(argv[i], "--eeprom") && i + 1 < argc) {
      eeprom = argv[++i];
    } else if (!strcmp(argv[i], "--i2c-stretch-us") && i + 1 < argc) {
      stretch_us = (uint32_t)strtoul(argv[++i], NULL, 10);
    } else if (!strcmp(argv[i], "--framing-error-every") && i + 1 < argc) {
      framing_every = strtoul(argv[++i], NULL, 10);
    } else if (!strcmp(argv[i], "--hang-at-us") && i + 1 < argc) {
      hang_at_us = strtoull(argv[++i], NULL, 10);
    } else if (!strcmp(argv[i], "--i2c-hang-after") && i + 1 < argc) {
      hang_after = strtol(argv[++i], NULL, 10);
    } else if (!strcmp(argv[i], "--stats") && i + 1 < argc) {
      stats_path = argv[++i];
    } else if (!strcmp(argv[i], "--slave-eeprom") && i + 1 < argc) {
      slave_eeprom = argv[++i];
    } else if (!strcmp(argv[i], "--text")) {
      text = 1;
    } else if (!strcmp(argv[i], "--fast")) {
      realtime = 0;

    } else if (!strcmp(argv[i], "--trace-i2c")) {
      g_trace_i2c += 1;
    } else {
      usage();
      return 2;
    }
  }
  if (!elf || !pulses) {
    usage();
    return 2;
  }
  avr_global_logger_set(quiet_logger);
  g_events = fopen(pulses, "w");
  if (!g_events) {
    fprintf(stderr, "board_harness: cannot write %s: %s\n", pulses, strerror(errno));
    return 1;
  }
  setvbuf(g_events, NULL, _IOLBF, 0);

  avr_t* master = load_board(elf);
  avr_t* slave = slave_elf ? load_board(slave_elf) : NULL;
  if (!master || (slave_elf && !slave)) {
    return 1;
  }
  if (eeprom) {
    eeprom_load(master, eeprom);
  }
  if (slave && slave_eeprom) {
    eeprom_load(slave, slave_eeprom);
  }
  static stats_t master_stats, slave_stats;
  stats_init(&master_stats, master);
  if (slave) {
    stats_init(&slave_stats, slave);
  }
  static eeprom_timing_t master_eeprom_timing, slave_eeprom_timing;
  eeprom_timing_init(&master_eeprom_timing, master);
  if (slave) {
    eeprom_timing_init(&slave_eeprom_timing, slave);
  }
  static uart_bridge_t master_uart, slave_uart;
  static pin_watch_t master_pins[SERVO_COUNT + 1], slave_pins[SERVO_COUNT + 1];
  static i2c_bus_t bus;
  if (uart_bridge_init(&master_uart, master, "") != 0) {
    return 1;
  }
  master_uart.framing_every = framing_every;
  if (slave && uart_bridge_init(&slave_uart, slave, "slave:") != 0) {
    return 1;
  }
  watch_pins(master, master_pins, "");
  if (slave) {
    watch_pins(slave, slave_pins, "slave:");
  }
  i2c_init(&bus, master, slave, device_present, stretch_us, hang_after);

  struct sigaction action;
  memset(&action, 0, sizeof(action));
  action.sa_handler = on_signal;
  sigaction(SIGINT, &action, NULL);
  sigaction(SIGTERM, &action, NULL);
  signal(SIGPIPE, SIG_IGN);

  if (text) {
    printf("emulated board: serial port %s, pulses in %s", master_uart.name, pulses);
    if (slave) {
      printf(", slave board serial port %s", slave_uart.name);
    }
    printf(" (57600 baud; Ctrl-C stops)\n");
  } else if (slave) {
    printf("{\"port\": \"%s\", \"pulses\": \"%s\", \"slave_port\": \"%s\"}\n", master_uart.name,
           pulses, slave_uart.name);
  } else {
    printf("{\"port\": \"%s\", \"pulses\": \"%s\"}\n", master_uart.name, pulses);
  }
  fflush(stdout);

  const uint64_t start_us = wall_us();
  uint64_t next_service = 0;
  int status = 0;
  while (!g_stop) {
    avr_t* next = (slave && slave->cycle < master->cycle) ? slave : master;
    const int state = avr_run(next);
    if (stats_path) {
      stats_step(next == master ? &master_stats : &slave_stats);
    }
    if (next == master) {
      i2c_apply_hold(&bus);
      if (hang_at_us && cycles_to_us(master, master->cycle) >= hang_at_us) {
        hang_at_us = 0;
        const uint32_t loop = master->flashend - 1u; /* last word: rjmp . */
        master->flash[loop] = 0xFF;
        master->flash[loop + 1] = 0xCF;
        master->pc = loop;
        fprintf(g_events, "{\"t_us\": %llu, \"loop_hung\": true}\n",
                (unsigned long long)cycles_to_us(master, master->cycle));
      }
    }
    if (slave) {
      i2c_deliver(&bus);
    }
    if (state == cpu_Done || state == cpu_Crashed) {
      fprintf(stderr, "board_harness: %s board stopped (%s)\n", next == master ? "master" : "slave",
              state == cpu_Done ? "done" : "crashed");
      status = state == cpu_Crashed ? 3 : 0;
      break;
    }
    if (master->cycle >= next_service) {
      next_service = master->cycle + SERVICE_CYCLES;
      uart_bridge_service(&master_uart);
      if (slave) {
        uart_bridge_service(&slave_uart);
      }
      if (realtime) {
        const uint64_t sim_us = cycles_to_us(master, master->cycle);
        const uint64_t real_us = wall_us() - start_us;
        if (sim_us > real_us + 2000u) {
          struct timespec pause = {0, (long)(sim_us - real_us) * 1000L};
          nanosleep(&pause, NULL);
        }
      }
    }
  }
  if (stats_path) {
    FILE* file = fopen(stats_path, "w");
    if (file) {
      fprintf(file, "{");
      stats_write(file, "master", &master_stats);
      if (slave) {
        fprintf(file, ", ");
        stats_write(file, "slave", &slave_stats);
      }
      fprintf(file, "}\n");
      fclose(file);
    }
  }
  if (eeprom) {
    eeprom_save(master, eeprom);
  }
  if (slave && slave_eeprom) {
    eeprom_save(slave, slave_eeprom);
  }
  fflush(g_events);
  fclose(g_events);
  return status;
}
