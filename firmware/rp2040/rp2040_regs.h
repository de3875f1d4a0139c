/* The RP2040 registers the corridor firmware touches, by the datasheet's
 * names and addresses (RP2040 Datasheet, build 2023: §2.14 resets, §2.19
 * IO_BANK0, §2.3.1 SIO, §4.5 PWM). Register-level: pico-sdk is not packaged
 * for Debian. */
#ifndef RP2040_REGS_H
#define RP2040_REGS_H
#include <stdint.h>

#define REG(a) (*(volatile uint32_t*)(a))

/* §2.14: RESETS, and its atomic clear alias (+0x3000) */
#define RESETS_BASE 0x4000c000u
#define RESETS_RESET REG(RESETS_BASE + 0x0)
#define RESETS_RESET_CLR REG(RESETS_BASE + 0x3000 + 0x0)
#define RESETS_RESET_DONE REG(RESETS_BASE + 0x8)
#define RESET_IO_BANK0 (1u << 5)
#define RESET_PADS_BANK0 (1u << 8)
#define RESET_PWM (1u << 14)

/* §2.19.6.1: GPIOn_CTRL, FUNCSEL in bits 4:0 */
#define IO_BANK0_BASE 0x40014000u
#define GPIO_CTRL(n) REG(IO_BANK0_BASE + 8u * (n) + 4u)
#define FUNCSEL_PWM 4u
#define FUNCSEL_SIO 5u

/* §2.3.1.7: SIO GPIO output and enable, with their set/clear aliases */
#define SIO_BASE 0xd0000000u
#define SIO_GPIO_OUT REG(SIO_BASE + 0x010)
#define SIO_GPIO_OUT_SET REG(SIO_BASE + 0x014)
#define SIO_GPIO_OUT_CLR REG(SIO_BASE + 0x018)
#define SIO_GPIO_OUT_XOR REG(SIO_BASE + 0x01c)
#define SIO_GPIO_OE_SET REG(SIO_BASE + 0x024)

/* §4.5.3: PWM slice n's registers, 0x14 apart; EN and INTR after them */
#define PWM_BASE 0x40050000u
#define PWM_CSR(n) REG(PWM_BASE + 0x14u * (n) + 0x00u)
#define PWM_DIV(n) REG(PWM_BASE + 0x14u * (n) + 0x04u)
#define PWM_CTR(n) REG(PWM_BASE + 0x14u * (n) + 0x08u)
#define PWM_CC(n) REG(PWM_BASE + 0x14u * (n) + 0x0cu)
#define PWM_TOP(n) REG(PWM_BASE + 0x14u * (n) + 0x10u)
#define PWM_EN REG(PWM_BASE + 0xa0u)
#define PWM_INTR REG(PWM_BASE + 0xa4u)
#define PWM_CSR_EN (1u << 0)
#define PWM_CSR_PH_CORRECT (1u << 1)
/* DIV: 8.4 fixed point, INT in bits 11:4, FRAC in bits 3:0 */
#define PWM_DIV_OF(integer, frac16) (((uint32_t)(integer) << 4) | (uint32_t)(frac16))

#endif
