# Sums what libzmp_ffi.a contributes to the firmware, from the linker map (make size):
# input sections `.text.* / .rodata.*` (flash) and `.data.* / .bss.*` (RAM) whose line ends
# with an address, a size and an object of libzmp_ffi.a (long section names wrap: the
# address, size and object then stand on the next line). Only the linked ones, after the
# map's "Linker script and memory map" line.
function hex(s,    i, v) {
    v = 0
    s = tolower(s)
    sub(/^0x/, "", s)
    for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v
}
/^Linker script and memory map/ { linked = 1 }
!linked { next }   # the map lists the discarded input sections first
{
    if ($1 ~ /^\./) section = $1
    if ($NF ~ /libzmp_ffi\.a/ && $(NF - 1) ~ /^0x/ && $(NF - 2) ~ /^0x/) {
        size = hex($(NF - 1))
        if (section ~ /^\.(text|rodata)/) flash += size
        else if (section ~ /^\.(data|bss)/) ram += size
    }
}
END { printf "zmp-ffi's part (libzmp_ffi.a): flash %d B, RAM %d B\n", flash, ram }
