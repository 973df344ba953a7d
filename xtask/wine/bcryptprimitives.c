/* bcryptprimitives.dll for the Wine prefix of `cargo xtask win64` (never shipped):
 * Rust's std on Windows draws its random seeds from ProcessPrng in
 * bcryptprimitives.dll (Windows 10 and later), which Debian 12's Wine 8.0 lacks.
 * This one fills the buffer from RtlGenRandom (advapi32's SystemFunction036), which
 * Wine has. Built by xtask with zig cc for x86_64-windows-gnu. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) {
            return FALSE;
        }
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
