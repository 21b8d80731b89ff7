// ---------------------------------------------------------------------------------------------
// hash.wgsl: the integer hashes of crates/wangnoise/src/hash.rs, bit for bit.
// All arithmetic is 32-bit unsigned and wraps, like Rust's wrapping_* operations.
// ---------------------------------------------------------------------------------------------

// pcg3d of Jarzynski & Olano (2020), "Hash Functions for GPU Rendering".
fn wn_pcg3d(v_in: vec3<u32>) -> vec3<u32> {
    var v = v_in * 1664525u + vec3<u32>(1013904223u);
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v = v ^ (v >> vec3<u32>(16u));
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    return v;
}

// pcg2d of Jarzynski & Olano (2020).
fn wn_pcg2d(v_in: vec2<u32>) -> vec2<u32> {
    var v = v_in * 1664525u + vec2<u32>(1013904223u);
    v.x += v.y * 1664525u;
    v.y += v.x * 1664525u;
    v = v ^ (v >> vec2<u32>(16u));
    v.x += v.y * 1664525u;
    v.y += v.x * 1664525u;
    v = v ^ (v >> vec2<u32>(16u));
    return v;
}

// One step of Blum Blum Shub, x^2 mod m, for m < 2^16 (the square fits in 32 bits).
fn wn_bbs(x: u32, m: u32) -> u32 {
    let r = x % m;
    return (r * r) % m;
}

// Non-negative remainder of a signed integer (Rust's rem_euclid), for 0 < m < 2^31. Unsigned
// arithmetic only: GLSL leaves % of negative operands undefined.
fn wn_wrap(x: i32, m: u32) -> u32 {
    if x >= 0 {
        return u32(x) % m;
    }
    return m - 1u - u32(-(x + 1)) % m;
}

// Floor division (Rust's div_euclid) for c > 0, in unsigned arithmetic.
fn wn_floor_div(x: i32, c: i32) -> i32 {
    if x >= 0 {
        return i32(u32(x) / u32(c));
    }
    return -1 - i32(u32(-(x + 1)) / u32(c));
}

// Leading zeros of x != 0 (integer steps: a float log2 polyfill would round).
fn wn_clz(x: u32) -> u32 {
    var n = 0u;
    var v = x;
    if v <= 0x0000ffffu {
        n += 16u;
        v = v << 16u;
    }
    if v <= 0x00ffffffu {
        n += 8u;
        v = v << 8u;
    }
    if v <= 0x0fffffffu {
        n += 4u;
        v = v << 4u;
    }
    if v <= 0x3fffffffu {
        n += 2u;
        v = v << 2u;
    }
    if v <= 0x7fffffffu {
        n += 1u;
    }
    return n;
}

// MD5's four round functions, each followed by the add-rotate step: b + rotl(a + f + m + k, s).
fn wn_md5_rotl(x: u32, s: u32) -> u32 {
    return (x << s) | (x >> (32u - s));
}
fn wn_md5_ff(a: u32, b: u32, c: u32, d: u32, m: u32, k: u32, s: u32) -> u32 {
    return b + wn_md5_rotl(((b & c) | (~b & d)) + a + k + m, s);
}
fn wn_md5_gg(a: u32, b: u32, c: u32, d: u32, m: u32, k: u32, s: u32) -> u32 {
    return b + wn_md5_rotl(((d & b) | (~d & c)) + a + k + m, s);
}
fn wn_md5_hh(a: u32, b: u32, c: u32, d: u32, m: u32, k: u32, s: u32) -> u32 {
    return b + wn_md5_rotl((b ^ c ^ d) + a + k + m, s);
}
fn wn_md5_ii(a: u32, b: u32, c: u32, d: u32, m: u32, k: u32, s: u32) -> u32 {
    return b + wn_md5_rotl((c ^ (b | ~d)) + a + k + m, s);
}

// MD5 (RFC 1321) of a 16-byte message given as four little-endian words (Tzeng & Wei 2008);
// returns the digest as four little-endian words. One padded block: the message, 0x80, zeros,
// the bit length 128. Unrolled, with RFC 1321's constants floor(2^32 |sin(i + 1)|) inline.
fn wn_md5_words(msg: vec4<u32>) -> vec4<u32> {
    var a = 0x67452301u;
    var b = 0xefcdab89u;
    var c = 0x98badcfeu;
    var d = 0x10325476u;
    a = wn_md5_ff(a, b, c, d, msg.x, 0xd76aa478u, 7u);
    d = wn_md5_ff(d, a, b, c, msg.y, 0xe8c7b756u, 12u);
    c = wn_md5_ff(c, d, a, b, msg.z, 0x242070dbu, 17u);
    b = wn_md5_ff(b, c, d, a, msg.w, 0xc1bdceeeu, 22u);
    a = wn_md5_ff(a, b, c, d, 0x80u, 0xf57c0fafu, 7u);
    d = wn_md5_ff(d, a, b, c, 0u, 0x4787c62au, 12u);
    c = wn_md5_ff(c, d, a, b, 0u, 0xa8304613u, 17u);
    b = wn_md5_ff(b, c, d, a, 0u, 0xfd469501u, 22u);
    a = wn_md5_ff(a, b, c, d, 0u, 0x698098d8u, 7u);
    d = wn_md5_ff(d, a, b, c, 0u, 0x8b44f7afu, 12u);
    c = wn_md5_ff(c, d, a, b, 0u, 0xffff5bb1u, 17u);
    b = wn_md5_ff(b, c, d, a, 0u, 0x895cd7beu, 22u);
    a = wn_md5_ff(a, b, c, d, 0u, 0x6b901122u, 7u);
    d = wn_md5_ff(d, a, b, c, 0u, 0xfd987193u, 12u);
    c = wn_md5_ff(c, d, a, b, 128u, 0xa679438eu, 17u);
    b = wn_md5_ff(b, c, d, a, 0u, 0x49b40821u, 22u);
    a = wn_md5_gg(a, b, c, d, msg.y, 0xf61e2562u, 5u);
    d = wn_md5_gg(d, a, b, c, 0u, 0xc040b340u, 9u);
    c = wn_md5_gg(c, d, a, b, 0u, 0x265e5a51u, 14u);
    b = wn_md5_gg(b, c, d, a, msg.x, 0xe9b6c7aau, 20u);
    a = wn_md5_gg(a, b, c, d, 0u, 0xd62f105du, 5u);
    d = wn_md5_gg(d, a, b, c, 0u, 0x02441453u, 9u);
    c = wn_md5_gg(c, d, a, b, 0u, 0xd8a1e681u, 14u);
    b = wn_md5_gg(b, c, d, a, 0x80u, 0xe7d3fbc8u, 20u);
    a = wn_md5_gg(a, b, c, d, 0u, 0x21e1cde6u, 5u);
    d = wn_md5_gg(d, a, b, c, 128u, 0xc33707d6u, 9u);
    c = wn_md5_gg(c, d, a, b, msg.w, 0xf4d50d87u, 14u);
    b = wn_md5_gg(b, c, d, a, 0u, 0x455a14edu, 20u);
    a = wn_md5_gg(a, b, c, d, 0u, 0xa9e3e905u, 5u);
    d = wn_md5_gg(d, a, b, c, msg.z, 0xfcefa3f8u, 9u);
    c = wn_md5_gg(c, d, a, b, 0u, 0x676f02d9u, 14u);
    b = wn_md5_gg(b, c, d, a, 0u, 0x8d2a4c8au, 20u);
    a = wn_md5_hh(a, b, c, d, 0u, 0xfffa3942u, 4u);
    d = wn_md5_hh(d, a, b, c, 0u, 0x8771f681u, 11u);
    c = wn_md5_hh(c, d, a, b, 0u, 0x6d9d6122u, 16u);
    b = wn_md5_hh(b, c, d, a, 128u, 0xfde5380cu, 23u);
    a = wn_md5_hh(a, b, c, d, msg.y, 0xa4beea44u, 4u);
    d = wn_md5_hh(d, a, b, c, 0x80u, 0x4bdecfa9u, 11u);
    c = wn_md5_hh(c, d, a, b, 0u, 0xf6bb4b60u, 16u);
    b = wn_md5_hh(b, c, d, a, 0u, 0xbebfbc70u, 23u);
    a = wn_md5_hh(a, b, c, d, 0u, 0x289b7ec6u, 4u);
    d = wn_md5_hh(d, a, b, c, msg.x, 0xeaa127fau, 11u);
    c = wn_md5_hh(c, d, a, b, msg.w, 0xd4ef3085u, 16u);
    b = wn_md5_hh(b, c, d, a, 0u, 0x04881d05u, 23u);
    a = wn_md5_hh(a, b, c, d, 0u, 0xd9d4d039u, 4u);
    d = wn_md5_hh(d, a, b, c, 0u, 0xe6db99e5u, 11u);
    c = wn_md5_hh(c, d, a, b, 0u, 0x1fa27cf8u, 16u);
    b = wn_md5_hh(b, c, d, a, msg.z, 0xc4ac5665u, 23u);
    a = wn_md5_ii(a, b, c, d, msg.x, 0xf4292244u, 6u);
    d = wn_md5_ii(d, a, b, c, 0u, 0x432aff97u, 10u);
    c = wn_md5_ii(c, d, a, b, 128u, 0xab9423a7u, 15u);
    b = wn_md5_ii(b, c, d, a, 0u, 0xfc93a039u, 21u);
    a = wn_md5_ii(a, b, c, d, 0u, 0x655b59c3u, 6u);
    d = wn_md5_ii(d, a, b, c, msg.w, 0x8f0ccc92u, 10u);
    c = wn_md5_ii(c, d, a, b, 0u, 0xffeff47du, 15u);
    b = wn_md5_ii(b, c, d, a, msg.y, 0x85845dd1u, 21u);
    a = wn_md5_ii(a, b, c, d, 0u, 0x6fa87e4fu, 6u);
    d = wn_md5_ii(d, a, b, c, 0u, 0xfe2ce6e0u, 10u);
    c = wn_md5_ii(c, d, a, b, 0u, 0xa3014314u, 15u);
    b = wn_md5_ii(b, c, d, a, 0u, 0x4e0811a1u, 21u);
    a = wn_md5_ii(a, b, c, d, 0x80u, 0xf7537e82u, 6u);
    d = wn_md5_ii(d, a, b, c, 0u, 0xbd3af235u, 10u);
    c = wn_md5_ii(c, d, a, b, msg.z, 0x2ad7d2bbu, 15u);
    b = wn_md5_ii(b, c, d, a, 0u, 0xeb86d391u, 21u);
    return vec4<u32>(0x67452301u + a, 0xefcdab89u + b, 0x98badcfeu + c, 0x10325476u + d);
}

// ---------------------------------------------------------------------------------------------
// Exact f64 products for Knuth's Poisson method (the CPU draws counts in f64: the comparison
// t > exp(-mean) must come out the same on the GPU, or whole impulses would differ). A positive
// f64 is kept as its IEEE bits, vec2(high word, low word); only what the loop needs is here:
// u32 / 2^32 as f64, the product of two such numbers rounded to nearest even, and t > g.
// ---------------------------------------------------------------------------------------------

// 32 x 32 -> 64 bit product, as vec2(high, low).
fn wn_mul32(a: u32, b: u32) -> vec2<u32> {
    let a0 = a & 0xffffu;
    let a1 = a >> 16u;
    let b0 = b & 0xffffu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
    let mid = (p00 >> 16u) + (p01 & 0xffffu) + (p10 & 0xffffu);
    let lo = (p00 & 0xffffu) | (mid << 16u);
    let hi = p11 + (p01 >> 16u) + (p10 >> 16u) + (mid >> 16u);
    return vec2<u32>(hi, lo);
}

// x / 2^32 as f64 bits (exact: 32 bits fit in 53).
fn wn_f64_unit(x: u32) -> vec2<u32> {
    if x == 0u {
        return vec2<u32>(0u, 0u);
    }
    let lz = wn_clz(x);
    // value = m * 2^(e - 52) with m = x << (21 + lz) over 53 bits; x in [2^(31-lz), 2^(32-lz)).
    let e = 1023u - 1u - lz; // biased exponent of x / 2^32
    let m = x << lz; // leading one at bit 31
    // 52 fraction bits: bits 30..0 of m, then 21 zero bits.
    let frac_hi = (m >> 11u) & 0xfffffu;
    let frac_lo = m << 21u;
    return vec2<u32>((e << 20u) | frac_hi, frac_lo);
}

// Product of two positive f64 (normal or zero), rounded to nearest even; no overflow or
// underflow handling (Knuth's loop stays far from both).
fn wn_f64_mul(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    if (a.x == 0u && a.y == 0u) || (b.x == 0u && b.y == 0u) {
        return vec2<u32>(0u, 0u);
    }
    let ea = i32(a.x >> 20u);
    let eb = i32(b.x >> 20u);
    // 53-bit significands as (hi 21 bits, lo 32 bits).
    let ah = (a.x & 0xfffffu) | 0x100000u;
    let bh = (b.x & 0xfffffu) | 0x100000u;
    let al = a.y;
    let bl = b.y;
    // 106-bit product in four 32-bit words w3..w0.
    let ll = wn_mul32(al, bl);
    let lh = wn_mul32(al, bh);
    let hl = wn_mul32(ah, bl);
    let hh64 = wn_mul32(ah, bh); // 21 x 21 bits: up to 42 bits
    let w0 = ll.y;
    var w1 = ll.x;
    var carry = 0u;
    var s = w1 + lh.y;
    carry += select(0u, 1u, s < w1);
    w1 = s;
    s = w1 + hl.y;
    carry += select(0u, 1u, s < w1);
    w1 = s;
    var w2 = hh64.y;
    var carry2 = 0u;
    s = w2 + lh.x;
    carry2 += select(0u, 1u, s < w2);
    w2 = s;
    s = w2 + hl.x;
    carry2 += select(0u, 1u, s < w2);
    w2 = s;
    s = w2 + carry;
    carry2 += select(0u, 1u, s < w2);
    w2 = s;
    let w3 = hh64.x + carry2;
    // The product lies in [2^104, 2^106): bit 105 of (w3:w2:w1:w0) set or not.
    let top = (w3 >> 9u) & 1u; // bit 105 = bit 9 of w3
    var e = ea + eb - 1023 + i32(top);
    // Keep 53 bits: shift right by 52 + top.
    let sh = 52u + top;
    // Extract bits [sh, sh + 53) as (hi 21, lo 32), the rest for rounding.
    // sh is 52 or 53: bits come from w1 (from bit sh - 32), w2 and w3.
    let r = sh - 32u; // 20 or 21
    let lo = (w1 >> r) | (w2 << (32u - r));
    let hi = (w2 >> r) | (w3 << (32u - r));
    // Rounding: the dropped bits are w1's low r bits and w0.
    let half = 1u << (r - 1u);
    let rem = w1 & ((1u << r) - 1u);
    var round_up = false;
    if rem > half || (rem == half && (w0 != 0u || (lo & 1u) == 1u)) {
        round_up = true;
    }
    var mlo = lo;
    var mhi = hi & 0x1fffffu;
    if round_up {
        mlo = lo + 1u;
        if mlo == 0u {
            mhi += 1u;
        }
        if mhi == 0x200000u {
            mhi = 0x100000u;
            e += 1;
        }
    }
    return vec2<u32>((u32(e) << 20u) | (mhi & 0xfffffu), mlo);
}

// a > b for non-negative f64 bits.
fn wn_f64_gt(a: vec2<u32>, b: vec2<u32>) -> bool {
    return a.x > b.x || (a.x == b.x && a.y > b.y);
}

// ---- Knuth's comparisons decided in f32 where they can be ------------------------------------
// The exact f64 product above costs about a hundred integer operations. The f32 product of the
// same n uniforms (each uniform and each product rounded once) is within a factor
// (1 +- 2^-23)^(2n) of the exact one, and the CPU's f64 product within (1 +- 2^-53)^n, so where
// the f32 product lies outside g (1 +- (n + 2) 2^-21) both compare with g alike. Only closer
// products (about (n + 2) 2^-20 of the draws) are redone in exact f64 from the same state, so the
// counts stay the CPU's bit for bit.

// exp(-mean) (f64 bits, positive) as an f32 rounded down (g32 <= g < g32 (1 + 2^-23)), or 0 where
// g is below 2^-100 and the f32 products could lose precision as subnormals: then always exact.
fn wn_f64_to_f32_down(g: vec2<u32>) -> f32 {
    let e = i32(g.x >> 20u) - 1023;
    if e < -100 {
        return 0.0;
    }
    let m = ((g.x & 0xfffffu) << 3u) | (g.y >> 29u);
    return bitcast<f32>((u32(e + 127) << 23u) | m);
}

// Knuth's test "t > g" for the f32 product t of `factors` uniforms: 1 yes, 0 no, 2 too close to
// tell in f32.
fn wn_poisson_above(t: f32, g32: f32, factors: u32) -> u32 {
    let d = f32(factors + 2u) * 4.76837158203125e-7;
    if t > g32 * (1.0 + d) {
        return 1u;
    }
    if t < g32 * (1.0 - d) {
        return 0u;
    }
    return 2u;
}

// x / 2^32 rounded to f32 (one rounding: the multiply by 2^-32 is exact).
fn wn_unit_f32(x: u32) -> f32 {
    return f32(x) * 2.3283064365386963e-10;
}

// The generator of Gabor's Poisson counts (the Lagae reference's): the LCG x *= 3039177861,
// the state itself the word.
fn wn_poisson_next(state: ptr<function, u32>) -> u32 {
    *state *= 3039177861u;
    return *state;
}

// Knuth's Poisson count: the number of factors x / 2^32 drawn from the generator before their
// product falls to exp(-mean) (g, f64 bits) or below, at most `cap`. Decided in f32 where that
// cannot differ from the CPU's f64, else in exact f64 from the same state.
fn wn_poisson_count(g: vec2<u32>, state: ptr<function, u32>, cap: u32) -> u32 {
    let g32 = wn_f64_to_f32_down(g);
    if g32 > 0.0 {
        let start = *state;
        var t = wn_unit_f32(wn_poisson_next(state));
        var n = 0u;
        loop {
            let above = wn_poisson_above(t, g32, n + 1u);
            if above == 0u || (above == 1u && n >= cap) {
                return n;
            }
            if above == 2u {
                break;
            }
            n += 1u;
            t *= wn_unit_f32(wn_poisson_next(state));
        }
        *state = start;
    }
    var t = wn_f64_unit(wn_poisson_next(state));
    var n = 0u;
    while wn_f64_gt(t, g) && n < cap {
        n += 1u;
        t = wn_f64_mul(t, wn_f64_unit(wn_poisson_next(state)));
    }
    return n;
}
