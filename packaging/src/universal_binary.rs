//! Joins thin 64-bit Mach-O files into one universal ("fat") binary, as
//! `lipo -create` does: a big-endian fat header, one fat_arch record per
//! slice, and each slice copied unchanged (its code signature stays valid)
//! at an offset aligned to 2^14 bytes, the page size of Apple silicon.

use std::path::{Path, PathBuf};

const FAT_MAGIC: u32 = 0xcafe_babe;
const MH_MAGIC_64: u32 = 0xfeed_facf;
const ALIGN_LOG2: u32 = 14;

/// (cputype, cpusubtype) of a thin little-endian 64-bit Mach-O file.
fn cpu(bytes: &[u8], path: &Path) -> Result<(u32, u32), String> {
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    match (word(0), word(4), word(8)) {
        (Some(MH_MAGIC_64), Some(cputype), Some(subtype)) => Ok((cputype, subtype)),
        _ => Err(format!("{} is not a thin 64-bit Mach-O file", path.display())),
    }
}

/// The universal binary of `slices`, in their order.
pub fn join(slices: &[(PathBuf, Vec<u8>)]) -> Result<Vec<u8>, String> {
    let align = 1usize << ALIGN_LOG2;
    let header_len = 8 + 20 * slices.len();
    let mut offset = header_len.next_multiple_of(align);
    let mut header = vec![];
    header.extend(FAT_MAGIC.to_be_bytes());
    header.extend(
        u32::try_from(slices.len())
            .map_err(|_| "too many slices")?
            .to_be_bytes(),
    );
    let mut placed = vec![];
    for (path, bytes) in slices {
        let (cputype, subtype) = cpu(bytes, path)?;
        let too_big = || format!("{} does not fit a 32-bit fat header", path.display());
        for field in [
            cputype,
            subtype,
            u32::try_from(offset).map_err(|_| too_big())?,
            u32::try_from(bytes.len()).map_err(|_| too_big())?,
            ALIGN_LOG2,
        ] {
            header.extend(field.to_be_bytes());
        }
        placed.push(offset);
        offset = (offset + bytes.len()).next_multiple_of(align);
    }
    let mut out = header;
    for ((_, bytes), at) in slices.iter().zip(placed) {
        out.resize(at, 0);
        out.extend_from_slice(bytes);
    }
    Ok(out)
}

/// Writes the universal binary of the thin files `slices` to `out`.
pub fn write(slices: &[PathBuf], out: &Path) -> Result<(), String> {
    let read: Vec<(PathBuf, Vec<u8>)> = slices
        .iter()
        .map(|p| {
            std::fs::read(p)
                .map(|b| (p.clone(), b))
                .map_err(|e| format!("reading {}: {e}", p.display()))
        })
        .collect::<Result<_, _>>()?;
    let bytes = join(&read)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    std::fs::write(out, bytes).map_err(|e| format!("writing {}: {e}", out.display()))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn thin(cputype: u32, subtype: u32, len: usize) -> Vec<u8> {
        let mut b = vec![0xab; len];
        b[0..4].copy_from_slice(&MH_MAGIC_64.to_le_bytes());
        b[4..8].copy_from_slice(&cputype.to_le_bytes());
        b[8..12].copy_from_slice(&subtype.to_le_bytes());
        b
    }

    fn be(bytes: &[u8], at: usize) -> u32 {
        u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
    }

    #[test]
    fn fat_header_places_each_slice_aligned_and_unchanged() {
        let x86 = thin(0x0100_0007, 3, 20_000);
        let arm = thin(0x0100_000c, 0, 5_000);
        let fat = join(&[(PathBuf::from("x86"), x86.clone()), (PathBuf::from("arm"), arm.clone())]).unwrap();
        assert_eq!((be(&fat, 0), be(&fat, 4)), (FAT_MAGIC, 2));
        // x86_64 at 16384; 16384 + 20000 rounds up to 49152 for arm64.
        assert_eq!(
            [be(&fat, 8), be(&fat, 12), be(&fat, 16), be(&fat, 20), be(&fat, 24)],
            [0x0100_0007, 3, 16384, 20_000, 14]
        );
        assert_eq!(
            [be(&fat, 28), be(&fat, 32), be(&fat, 36), be(&fat, 40), be(&fat, 44)],
            [0x0100_000c, 0, 49152, 5_000, 14]
        );
        assert_eq!(&fat[16384..36384], &x86[..]);
        assert_eq!(&fat[49152..], &arm[..]);
    }

    #[test]
    fn refuses_what_is_not_thin_mach_o() {
        let err = join(&[(PathBuf::from("lib.so"), b"\x7fELF0000000000".to_vec())]).unwrap_err();
        assert!(err.contains("lib.so is not a thin 64-bit Mach-O"), "{err}");
    }
}
