//! The two checksums on the wire.
//!
//! - [`dynamixel`]: Dynamixel protocol 2.0's CRC-16 (polynomial 0x8005, initial value 0,
//!   not reflected, no final XOR; the catalogue name is CRC-16/UMTS, also BUYPASS).
//! - [`ccitt`]: the sensor board's CRC-16/CCITT-FALSE (polynomial 0x1021, initial value
//!   0xFFFF, not reflected, no final XOR).
//!
//! Both are computed bit by bit (a few hundred bytes per tick: a table would buy nothing
//! measurable and cost 512 bytes on the board's microcontroller).

/// A non-reflected CRC-16 of `bytes` with polynomial `poly` from `init`.
const fn crc16(bytes: &[u8], poly: u16, init: u16) -> u16 {
    let mut crc = init;
    let mut i = 0;
    while i < bytes.len() {
        crc ^= (bytes[i] as u16) << 8;
        let mut b = 0;
        while b < 8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ poly
            } else {
                crc << 1
            };
            b += 1;
        }
        i += 1;
    }
    crc
}

/// Dynamixel protocol 2.0's CRC-16 of `bytes` (the packet from its header up to, not
/// including, the CRC field).
pub const fn dynamixel(bytes: &[u8]) -> u16 {
    crc16(bytes, 0x8005, 0)
}

/// The sensor board's CRC-16/CCITT-FALSE of `bytes`.
pub const fn ccitt(bytes: &[u8]) -> u16 {
    crc16(bytes, 0x1021, 0xFFFF)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The catalogue's check value: the CRC of the ASCII bytes "123456789".
    #[test]
    fn check_values_of_the_crc_catalogue() {
        assert_eq!(dynamixel(b"123456789"), 0xFEE8); // CRC-16/UMTS
        assert_eq!(ccitt(b"123456789"), 0x29B1); // CRC-16/IBM-3740 (CCITT-FALSE)
    }

    /// ROBOTIS's published ping instruction for id 1: FF FF FD 00 01 03 00 01, CRC 0x4E19.
    #[test]
    fn the_published_ping_packet() {
        let p = [0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01];
        assert_eq!(dynamixel(&p), 0x4E19);
    }
}
