//! The byte format between `cet` and its plugin hosts: each message is a
//! little-endian `u32` length followed by that many bytes of postcard
//! (serde's compact binary form). Binary because a frame of the interface
//! carries every window's drawing (100 sine curves are about 100,000
//! points), which JSON would take milliseconds to write and read.

use std::io::{self, Read, Write};

use serde::{de::DeserializeOwned, Serialize};

/// The largest message either side accepts: far above any real frame, low
/// enough that a garbled length cannot make the reader allocate the machine.
pub const MAX_MESSAGE: usize = 256 << 20;

/// Writes one message and flushes.
pub fn write<T: Serialize>(out: &mut (impl Write + ?Sized), message: &T) -> io::Result<()> {
    let bytes = postcard::to_stdvec(message).map_err(io::Error::other)?;
    let len = u32::try_from(bytes.len()).map_err(io::Error::other)?;
    out.write_all(&len.to_le_bytes())?;
    out.write_all(&bytes)?;
    out.flush()
}

/// Reads one message's bytes; `None` at a clean end of the stream.
pub fn read_bytes(input: &mut impl Read) -> io::Result<Option<Vec<u8>>> {
    let mut len = [0u8; 4];
    match input.read_exact(&mut len) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(None),
        Err(e) => return Err(e),
    }
    let len = u32::from_le_bytes(len) as usize;
    if len > MAX_MESSAGE {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("a message of {len} bytes (at most {MAX_MESSAGE})"),
        ));
    }
    let mut bytes = vec![0u8; len];
    input.read_exact(&mut bytes)?;
    Ok(Some(bytes))
}

/// Decodes a message read by [`read_bytes`].
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    postcard::from_bytes(bytes)
        .map_err(|e| format!("{} bytes that are not a message ({e})", bytes.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_round_trip_and_garbage_is_refused() {
        let mut buf = Vec::new();
        write(&mut buf, &(7u32, vec![1.5f32, -2.0], "x".to_owned())).expect("written");
        write(&mut buf, &3u8).expect("written");
        let mut r = &buf[..];
        let first = read_bytes(&mut r).expect("read").expect("a message");
        let back: (u32, Vec<f32>, String) = decode(&first).expect("decoded");
        assert_eq!(back, (7, vec![1.5, -2.0], "x".to_owned()));
        let second = read_bytes(&mut r).expect("read").expect("a message");
        assert_eq!(decode::<u8>(&second), Ok(3));
        assert!(read_bytes(&mut r).expect("clean end").is_none());
        // A length past the limit is an error, not an allocation.
        let mut huge = &(u32::MAX).to_le_bytes()[..];
        assert!(read_bytes(&mut huge).is_err());
        assert!(decode::<(u32, String)>(&[0xff]).is_err());
    }

    #[test]
    fn a_drawing_crosses_as_it_was() {
        use phenotype_api::{DrawList, Rgba};
        let mut list = DrawList::new();
        list.polyline(
            [[0.25, -1.0], [3.5, 2.0], [f32::MAX, 0.0]],
            Rgba::BLACK,
            2.0,
        );
        list.disc([0.5, 0.5], 0.1, Rgba::rgb(1, 2, 3));
        let mut buf = Vec::new();
        write(&mut buf, &list).expect("written");
        let mut r = &buf[..];
        let bytes = read_bytes(&mut r).expect("read").expect("a message");
        assert_eq!(decode::<DrawList>(&bytes), Ok(list.clone()));
        // And through a text format, as before.
        let json = serde_json::to_string(&list).expect("json");
        assert_eq!(serde_json::from_str::<DrawList>(&json).expect("back"), list);
    }
}
