// MSS engine: carving arrays out of one block of memory handed in by the host.
// The engine never allocates: the host (RTAlloc in the plugin, plain memory in tests)
// gives one block; the same layout code first measures it, then carves it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mss {

// A bump allocator over caller-owned memory. With base == nullptr it only counts
// bytes, so `measure` and `carve` share one code path and can never disagree.
class Arena {
public:
    static constexpr std::size_t kAlign = 64; // cache line; enough for any SIMD width

    Arena() = default;
    Arena(void* base, std::size_t bytes): mBase(static_cast<char*>(base)), mCapacity(bytes) {}

    template <typename T> T* take(std::size_t count) {
        std::size_t offset = (mUsed + kAlign - 1) & ~(kAlign - 1);
        std::size_t bytes = count * sizeof(T);
        mUsed = offset + bytes;
        if (!mBase || mUsed > mCapacity) {
            mOverflow = mBase != nullptr;
            return nullptr;
        }
        return reinterpret_cast<T*>(mBase + offset);
    }

    std::size_t used() const { return mUsed + kAlign; } // slack for an unaligned base
    bool overflowed() const { return mOverflow; }

private:
    char* mBase = nullptr;
    std::size_t mCapacity = 0;
    std::size_t mUsed = 0;
    bool mOverflow = false;
};

// Aligns the first take() to kAlign even when the base block is not aligned.
inline Arena alignedArena(void* base, std::size_t bytes) {
    auto addr = reinterpret_cast<std::uintptr_t>(base);
    std::size_t pad = (Arena::kAlign - (addr % Arena::kAlign)) % Arena::kAlign;
    if (pad > bytes)
        return Arena(base, 0);
    return Arena(static_cast<char*>(base) + pad, bytes - pad);
}

} // namespace mss
