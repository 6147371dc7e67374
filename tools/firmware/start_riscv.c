/* start_riscv.c: the smallest bare-metal RISC-V start-up for app.c: set the
 * stack pointer, zero .bss, call main, stop. No libc is linked. */
extern char __bss_start[], __bss_end[];
int main(void);

volatile int fw_exit_status;

__attribute__((used)) static void start_c(void)
{
    for (char *p = __bss_start; p < __bss_end; p++)
        *p = 0;
    fw_exit_status = main();
    for (;;)
        ;
}

__asm__(".section .text.start\n"
        ".global _start\n"
        "_start:\n"
        "    la sp, __stack_top\n"
        "    call start_c\n"
        "1:  j 1b\n");
