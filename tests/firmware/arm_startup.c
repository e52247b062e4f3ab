/* Bare-metal start of the harness on an emulated MPS2 board (qemu-system-arm): the
 * vector table, .data and .bss set up, the FPU enabled where there is one, output and
 * exit through Arm semihosting, SysTick as the clock. No libc. */
#include <stdint.h>

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
int harness_main(void);

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* GCC may call these for the harness's own array initialisations, even freestanding. */
void *memset(void *dst, int c, unsigned int n);
void *memcpy(void *dst, const void *src, unsigned int n);

void *memset(void *dst, int c, unsigned int n)
{
    unsigned char *d = dst;
    while (n-- > 0) {
        *d++ = (unsigned char)c;
    }
    return dst;
}

void *memcpy(void *dst, const void *src, unsigned int n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    while (n-- > 0) {
        *d++ = *s++;
    }
    return dst;
}

static char buffer[200];

void emit(const char *line)
{
    int i = 0;
    while (line[i] != 0 && i < (int)sizeof buffer - 2) {
        buffer[i] = line[i];
        i++;
    }
    buffer[i] = '\n';
    buffer[i + 1] = 0;
    semihost(0x04, buffer); /* SYS_WRITE0 */
}

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

uint32_t platform_clock(void)
{
    return SYST_CVR;
}

static void stop(uint32_t reason)
{
    semihost(0x18, (const void *)(uintptr_t)reason); /* SYS_EXIT */
    for (;;) {
    }
}

void reset_handler(void)
{
    uint32_t *src = &_sidata;
    uint32_t *dst;
#if defined(__ARM_FP)
    /* Full access to CP10 and CP11 (the FPU) before any floating-point instruction. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n isb" ::: "memory");
#endif
    for (dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    for (dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enabled, processor clock, no interrupt */
    stop(harness_main() == 0 ? 0x20026u : 0x20024u);
}

static void fault(void)
{
    emit("X fault");
    stop(0x20024u); /* ADP_Stopped_RunTimeErrorUnknown */
}

__attribute__((section(".vectors"), used)) void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&_estack, reset_handler, fault, fault, fault, fault, fault,
    0, 0, 0, 0, fault, fault, 0, fault, fault,
};
