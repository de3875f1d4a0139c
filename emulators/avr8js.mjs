// Runs an ATmega328P firmware ELF under avr8js (Wokwi's AVR emulator,
// pinned in package-lock.json) and writes the trace simavr writes for the
// corridor firmware, by the names simavr uses (docs/avr8js.md): OC1A (PB1)
// as a 1-bit wire, and PORTD, OCR1AL, OCR1AH, ICR1L, ICR1H, TCCR1A, TCCR1B
// as 8-bit vectors, each at every write. Timescale 100 ps: one CPU cycle
// at 16 MHz is 625 of them, so every time is exact. The run ends where the
// firmware ends (a SLEEP with interrupts off, as simavr ends) or at
// --duration. Deterministic: the emulator's cycle count, never the wall's.
//
//   node emulators/avr8js.mjs FIRMWARE.elf -o RUN.vcd [--duration 10s] [--clock 16000000]
import fs from 'node:fs';
import { AVRIOPort, AVRTimer, CPU, avrInstruction, portBConfig, portDConfig, timer0Config, timer1Config, timer2Config } from 'avr8js';

function fail(msg) {
  process.stderr.write(`avr8js: error: ${msg}\n`);
  process.exit(2);
}
const argv = process.argv.slice(2);
let image = null, out = null, seconds = 10, hz = 16e6;
for (let i = 0; i < argv.length; ++i) {
  const a = argv[i];
  if (a === '-o') out = argv[++i];
  else if (a === '--duration') {
    const m = /^([0-9.]+)(s|ms)?$/.exec(argv[++i] ?? '');
    if (!m) fail('--duration: a duration in s or ms');
    seconds = Number(m[1]) / (m[2] === 'ms' ? 1000 : 1);
  } else if (a === '--clock') hz = Number(argv[++i]);
  else if (a.startsWith('-')) fail(`unknown option ${a}`);
  else image = a;
}
if (!image || !out) fail('usage: avr8js.mjs FIRMWARE.elf -o RUN.vcd [--duration 10s]');
if (!(hz > 0) || 1e10 % hz !== 0) fail('--clock: a clock whose cycle is a whole number of 100 ps');

// The ELF's loadable segments below 0x800000 (the flash; .data's load image
// after .text; simavr's .mmcu metadata at 0x910000 is not code)
const b = fs.readFileSync(image);
if (b.length < 52 || b.readUInt32BE(0) !== 0x7f454c46) fail(`${image}: not an ELF`);
const flash = new Uint8Array(0x8000);
const phoff = b.readUInt32LE(28), phentsize = b.readUInt16LE(42), phnum = b.readUInt16LE(44);
for (let i = 0; i < phnum; ++i) {
  const p = phoff + i * phentsize;
  if (b.readUInt32LE(p) !== 1) continue;
  const offset = b.readUInt32LE(p + 4), paddr = b.readUInt32LE(p + 12), filesz = b.readUInt32LE(p + 16);
  if (!filesz || paddr >= 0x800000) continue;
  if (paddr + filesz > flash.length) fail(`${image}: a segment beyond the ATmega328P's 32 KiB of flash`);
  flash.set(b.subarray(offset, offset + filesz), paddr);
}
const cpu = new CPU(new Uint16Array(flash.buffer));
new AVRTimer(cpu, timer0Config);
new AVRTimer(cpu, timer1Config);
new AVRTimer(cpu, timer2Config);
const portB = new AVRIOPort(cpu, portBConfig);
new AVRIOPort(cpu, portDConfig);

const perCycle = 1e10 / hz;  // 100 ps units a cycle
const lines = [];
let stamped = -1;
const stamp = () => {
  const t = cpu.cycles * perCycle;
  if (t !== stamped) { lines.push(`#${t}`); stamped = t; }
};
const names = ['OC1A', 'PORTD', 'OCR1AL', 'OCR1AH', 'ICR1L', 'ICR1H', 'TCCR1A', 'TCCR1B'];
const id = (name) => String.fromCharCode(33 + names.indexOf(name));
// every write of a traced register, as simavr's trace writes it, then the
// peripheral's own hook
const addr = { PORTD: 0x2b, OCR1AL: 0x88, OCR1AH: 0x89, ICR1L: 0x86, ICR1H: 0x87, TCCR1A: 0x80, TCCR1B: 0x81 };
for (const [name, a] of Object.entries(addr)) {
  const prev = cpu.writeHooks[a];
  cpu.writeHooks[a] = (value, old, address, mask) => {
    stamp();
    lines.push(`b${value.toString(2).padStart(8, '0')} ${id(name)}`);
    return prev ? prev(value, old, address, mask) : false;
  };
}
let oc1a = -1;
portB.addListener(() => {
  const level = portB.pinState(1) === 1 ? 1 : portB.pinState(1) === 0 ? 0 : -1;  // PinState.High / Low
  if (level === oc1a) return;
  oc1a = level;
  stamp();
  lines.push(`${level < 0 ? 'z' : level}!`);
});

const end = Math.round(seconds * hz);
let why = 'the duration';
while (cpu.cycles < end) {
  // SLEEP (avr8js does not model it) with interrupts off: the firmware's end
  if (cpu.progMem[cpu.pc] === 0x9588 && !(cpu.data[0x5f] & 0x80)) { why = 'the firmware sleeping with interrupts off'; break; }
  avrInstruction(cpu);
  cpu.tick();
}
const head = [`$comment avr8js ${JSON.parse(fs.readFileSync(new URL('./node_modules/avr8js/package.json', import.meta.url))).version} running ${image} at ${hz} Hz (emulators/avr8js.mjs) $end`,
  '$timescale 100ps $end', '$scope module logic $end', '$var wire 1 ! OC1A $end'];
for (const n of names.slice(1)) head.push(`$var wire 8 ${id(n)} ${n} $end`);
head.push('$upscope $end', '$enddefinitions $end', '$dumpvars', 'x!');
for (const n of names.slice(1)) head.push(`bxxxxxxxx ${id(n)}`);
head.push('$end');
stamp();
fs.writeFileSync(out, head.join('\n') + '\n' + lines.join('\n') + '\n');
process.stderr.write(`avr8js: ${out} (${(cpu.cycles / hz).toFixed(6)} s simulated, to ${why})\n`);
