// Runs a bare-metal RP2040 image under rp2040js (Wokwi's emulator, pinned in
// package-lock.json) for a set simulated time and writes what it did as a
// VCD at timescale 1 ns (docs/rp2040js.md):
//   - each GPIO asked for, a 1-bit wire GPIOn (z while the pin is an input);
//   - every write to the PWM block at the simulated nanosecond it is made,
//     as a 32-bit variable named as the datasheet names the register,
//     prefixed PWM_ (PWM_CH0_CSR … PWM_CH7_TOP, PWM_EN, PWM_INTR, …), the
//     value the register is given (an atomic alias's resolved);
//   - a final time stamp at the end of the run.
// Deterministic: the emulator's clock, never the wall's.
//
//   node emulators/rp2040.mjs IMAGE.elf|IMAGE.bin -o RUN.vcd [--duration 4.5s] [--gpio 0,2,3,4,5]
import fs from 'node:fs';
import { GPIOPinState, Simulator } from 'rp2040js';

const FLASH = 0x10000000;

function fail(msg) {
  process.stderr.write(`rp2040: error: ${msg}\n`);
  process.exit(2);
}

function parseArgs(argv) {
  const o = { image: null, out: null, durationNs: 1e9, gpio: [0] };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '-o') o.out = argv[++i];
    else if (a === '--duration') o.durationNs = duration(argv[++i]);
    else if (a === '--gpio') o.gpio = argv[++i].split(',').map((s) => pin(s));
    else if (a === '-h' || a === '--help') {
      process.stdout.write(fs.readFileSync(new URL(import.meta.url)).toString().split('\n').filter((l) => l.startsWith('//')).map((l) => l.slice(3)).join('\n') + '\n');
      process.exit(0);
    } else if (a.startsWith('-')) fail(`unknown option ${a}`);
    else o.image = a;
  }
  if (!o.image || !o.out) fail('usage: rp2040.mjs IMAGE -o RUN.vcd [--duration 4.5s] [--gpio 0,2,3]');
  return o;
}

function duration(text) {
  const m = /^([0-9]+(?:\.[0-9]+)?)\s*(s|ms|us|ns)?$/.exec(text ?? '');
  if (!m) fail(`--duration: '${text}' is not a duration (s, ms, us, ns)`);
  const unit = { s: 1e9, ms: 1e6, us: 1e3, ns: 1 }[m[2] ?? 's'];
  return Math.round(Number(m[1]) * unit);
}

function pin(s) {
  const n = Number(s);
  if (!Number.isInteger(n) || n < 0 || n > 29) fail(`--gpio: '${s}' is not a GPIO 0..29`);
  return n;
}

// The image's bytes at their flash offsets: an ELF's loadable segments by
// their physical (load) address, or a raw binary from the flash's start.
function loadImage(path, flash) {
  const b = fs.readFileSync(path);
  if (b.length >= 52 && b.readUInt32BE(0) === 0x7f454c46) {
    if (b[4] !== 1 || b[5] !== 1) fail(`${path}: not a 32-bit little-endian ELF`);
    const phoff = b.readUInt32LE(28), phentsize = b.readUInt16LE(42), phnum = b.readUInt16LE(44);
    let loaded = 0;
    for (let i = 0; i < phnum; ++i) {
      const p = phoff + i * phentsize;
      if (b.readUInt32LE(p) !== 1) continue; // PT_LOAD
      const offset = b.readUInt32LE(p + 4), paddr = b.readUInt32LE(p + 12), filesz = b.readUInt32LE(p + 16);
      if (filesz === 0) continue;
      if (paddr < FLASH || paddr + filesz > FLASH + flash.length) fail(`${path}: a segment at 0x${paddr.toString(16)} is outside the flash`);
      flash.set(b.subarray(offset, offset + filesz), paddr - FLASH);
      loaded += filesz;
    }
    if (!loaded) fail(`${path}: no loadable segment`);
    return;
  }
  if (b.length > flash.length) fail(`${path}: larger than the flash`);
  flash.set(b, 0);
}

const o = parseArgs(process.argv.slice(2));
const sim = new Simulator();
const mcu = sim.rp2040;
const clock = sim.clock;
mcu.logger = { debug() {}, info() {}, warn() {}, error(c, m) { process.stderr.write(`rp2040js: ${c}: ${m}\n`); } };
loadImage(o.image, mcu.flash);
// No bootrom and no boot2: the core starts at the image's vector table, as
// the bootrom leaves it after boot2 (docs/rp2040js.md)
mcu.core.VTOR = FLASH;
mcu.core.reset();

// The VCD's variables: the GPIOs, then the PWM registers
const vars = [];
const id = (k) => {
  let s = '';
  do { s += String.fromCharCode(33 + (k % 94)); k = Math.floor(k / 94) - 1; } while (k >= 0);
  return s;
};
const gpioVar = new Map();
for (const g of o.gpio) { gpioVar.set(g, vars.length); vars.push({ name: `GPIO${g}`, width: 1 }); }
const REG = ['CSR', 'DIV', 'CTR', 'CC', 'TOP'];
const RESET = { CSR: 0, DIV: 0x10, CTR: 0, CC: 0, TOP: 0xffff }; // the datasheet's reset values (§4.5.3)
const pwmVar = new Map();
for (let ch = 0; ch < 8; ++ch)
  for (let r = 0; r < 5; ++r) { pwmVar.set(ch * 0x14 + r * 4, vars.length); vars.push({ name: `PWM_CH${ch}_${REG[r]}`, width: 32, init: RESET[REG[r]] }); }
for (const [off, name] of [[0xa0, 'EN'], [0xa4, 'INTR'], [0xa8, 'INTE'], [0xac, 'INTF']]) {
  pwmVar.set(off, vars.length);
  vars.push({ name: `PWM_${name}`, width: 32, init: 0 });
}

const lines = [];
let stamped = -1;
const stamp = (t) => { if (t !== stamped) { lines.push(`#${t}`); stamped = t; } };
const now = () => Math.round(clock.nanos);
const level = (s) => (s === GPIOPinState.High ? '1' : s === GPIOPinState.Low ? '0' : 'z');
for (const [g, v] of gpioVar) {
  mcu.gpio[g].addListener((state) => { stamp(now()); lines.push(`${level(state)}${id(v)}`); });
}
const write = mcu.pwm.writeUint32.bind(mcu.pwm);
mcu.pwm.writeUint32 = (offset, value) => {
  const v = pwmVar.get(offset);
  if (v !== undefined) { stamp(now()); lines.push(`b${(value >>> 0).toString(2)} ${id(v)}`); }
  write(offset, value);
};

// Run: instruction by instruction at clk_sys; a core waiting (WFI) skips to
// the emulator's next alarm. A core waiting with no alarm left to wake it
// (the firmware has finished and stopped its timers) ends the run there,
// as simavr ends at a sleep with interrupts off.
let end = o.durationNs;
let why = 'the duration';
while (clock.nanos < end) {
  if (mcu.core.waiting) {
    const next = clock.nanosToNextAlarm;
    if (!clock.nextAlarm || !Number.isFinite(next)) {
      end = now();
      why = 'the core waiting with nothing left to wake it';
      break;
    }
    clock.tick(Math.max(0, Math.min(next, end - clock.nanos)));
  } else {
    const cycles = mcu.core.executeInstruction();
    clock.tick(cycles * (1e9 / mcu.clkSys));
  }
}

const head = [`$comment rp2040js ${JSON.parse(fs.readFileSync(new URL('./node_modules/rp2040js/package.json', import.meta.url))).version} running ${o.image} for ${end} ns (emulators/rp2040.mjs) $end`,
  '$timescale 1ns $end', '$scope module rp2040 $end'];
vars.forEach((v, k) => head.push(`$var wire ${v.width} ${id(k)} ${v.name} $end`));
head.push('$upscope $end', '$enddefinitions $end', '#0', '$dumpvars');
vars.forEach((v, k) => head.push(v.width === 1 ? `${level(mcu.gpio[Number(v.name.slice(4))].value ?? GPIOPinState.Input) === '1' ? 'z' : 'z'}${id(k)}` : `b${v.init.toString(2)} ${id(k)}`));
head.push('$end');
if (stamped === 0) lines.shift(); // the #0 above holds the first changes too
stamp(end);
fs.writeFileSync(o.out, head.join('\n') + '\n' + lines.join('\n') + '\n');
process.stderr.write(`rp2040: ${o.out} (${(end / 1e9).toFixed(6)} s simulated, to ${why})\n`);
