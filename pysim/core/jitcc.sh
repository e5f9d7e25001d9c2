#!/bin/sh
# The C compiler that CasADi's JIT calls (pysim.core.jit): "jitcc.sh CACHE CC FLAGS... -c SOURCE -o OBJECT".
# The object is kept in the folder CACHE under the SHA-256 of the compiler's
# version, the flags and the source's content: a later process that generates the same C source
# (the same model functions) copies the object instead of compiling it again.  CasADi names an
# integrator's code after its temporary file (CASADI_PREFIX jit_tmpXXXXXX): the key reads the source
# with that name replaced, and a hit renames the object's symbols to the new name (objcopy).
# Anything unusual (no sha256sum or objcopy, an unwritable cache, an argument list of another form)
# compiles as plain CC does.
cache=$1
cc=$2
shift 2
src=
obj=
prev=
for a in "$@"; do
    case $prev in -o) obj=$a ;; esac
    case $a in *.c) src=$a ;; esac
    prev=$a
done
if [ -z "$src" ] || [ -z "$obj" ] || [ -z "$cache" ] || ! command -v sha256sum >/dev/null 2>&1 \
   || ! mkdir -p "$cache" 2>/dev/null || [ ! -w "$cache" ]; then
    exec "$cc" "$@"
fi
flags=
prev=
for a in "$@"; do
    case $prev in -o) prev=$a; continue ;; esac
    case $a in -o|*.c) ;; *) flags="$flags $a" ;; esac
    prev=$a
done
name=$(sed -n 's/^ *#define CASADI_PREFIX(ID) \(jit_tmp[A-Za-z0-9]*\)_ ## ID.*/\1/p' "$src" | head -n 1)
key=$( { command -v "$cc"; "$cc" --version 2>&1; echo "$flags"
         if [ -n "$name" ]; then sed "s/$name/JIT_NAME/g" "$src"; else cat "$src"; fi; } | sha256sum | cut -c1-40)
# the cached object is "KEY-NAME.o": the name it was compiled with travels with it in one rename
hit=
for f in "$cache/$key"-*.o; do
    [ -f "$f" ] && hit=$f && break
done
if [ -n "$hit" ]; then
    old=${hit##*/$key-}
    old=${old%.o}
    if [ "$old" = "$name" ]; then
        cp "$hit" "$obj" 2>/dev/null && exit 0
    elif [ -n "$old" ] && [ -n "$name" ] && command -v objcopy >/dev/null 2>&1; then
        map="$obj.syms"
        nm "$hit" 2>/dev/null | awk '{print $NF}' | grep "^${old}_" \
            | sed "s/^${old}_\(.*\)$/${old}_\1 ${name}_\1/" > "$map" \
            && [ -s "$map" ] && objcopy --redefine-syms="$map" "$hit" "$obj" 2>/dev/null && rm -f "$map" && exit 0
        rm -f "$map"
    fi
fi
"$cc" "$@" || exit $?
tmp="$cache/$key.$$.tmp"
cp "$obj" "$tmp" 2>/dev/null && mv -f "$tmp" "$cache/$key-$name.o" 2>/dev/null
rm -f "$tmp" 2>/dev/null
exit 0
