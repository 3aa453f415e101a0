//! Enough of the protobuf wire format to read saltus's own messages back from its files
//! (`particlestates.ParticleStates`, `flowfield.FlowField`): fields by number, varints, 32- and
//! 64-bit scalars, length-delimited bytes and packed repeated numbers.

/// One field's value as the wire holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value<'a> {
    Varint(u64),
    Fixed64(u64),
    Bytes(&'a [u8]),
    Fixed32(u32),
}

fn varint(b: &[u8], at: &mut usize) -> Result<u64, String> {
    let mut x = 0u64;
    for shift in (0..64).step_by(7) {
        let byte = *b.get(*at).ok_or("a varint runs past the message")?;
        *at += 1;
        x |= ((byte & 0x7f) as u64) << shift;
        if byte & 0x80 == 0 {
            return Ok(x);
        }
    }
    Err("a varint longer than ten bytes".into())
}

fn take<'a>(b: &'a [u8], at: &mut usize, n: usize) -> Result<&'a [u8], String> {
    let end = at.checked_add(n).filter(|&e| e <= b.len()).ok_or("a field runs past the message")?;
    let s = &b[*at..end];
    *at = end;
    Ok(s)
}

/// The fields of a message, in wire order.
pub fn fields(b: &[u8]) -> Result<Vec<(u32, Value<'_>)>, String> {
    let mut out = Vec::new();
    let mut at = 0;
    while at < b.len() {
        let key = varint(b, &mut at)?;
        let number = (key >> 3) as u32;
        let value = match key & 7 {
            0 => Value::Varint(varint(b, &mut at)?),
            1 => Value::Fixed64(u64::from_le_bytes(take(b, &mut at, 8)?.try_into().expect("eight bytes"))),
            2 => {
                let n = varint(b, &mut at)? as usize;
                Value::Bytes(take(b, &mut at, n)?)
            }
            5 => Value::Fixed32(u32::from_le_bytes(take(b, &mut at, 4)?.try_into().expect("four bytes"))),
            w => return Err(format!("wire type {w} of field {number} is not read here")),
        };
        out.push((number, value));
    }
    Ok(out)
}

/// Every double of field `number`, packed or not.
pub fn doubles(f: &[(u32, Value)], number: u32) -> Vec<f64> {
    let mut out = Vec::new();
    for (n, v) in f.iter().filter(|(n, _)| *n == number) {
        let _ = n;
        match v {
            Value::Fixed64(x) => out.push(f64::from_bits(*x)),
            Value::Bytes(b) => out.extend(b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().expect("eight")))),
            _ => {}
        }
    }
    out
}

/// Every float of field `number`, packed or not.
pub fn floats(f: &[(u32, Value)], number: u32) -> Vec<f32> {
    let mut out = Vec::new();
    for (_, v) in f.iter().filter(|(n, _)| *n == number) {
        match v {
            Value::Fixed32(x) => out.push(f32::from_bits(*x)),
            Value::Bytes(b) => out.extend(b.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("four")))),
            _ => {}
        }
    }
    out
}

/// The last varint of field `number` (0, protobuf's default, when absent).
pub fn uint(f: &[(u32, Value)], number: u32) -> u64 {
    f.iter()
        .rev()
        .find_map(|(n, v)| match v {
            Value::Varint(x) if *n == number => Some(*x),
            _ => None,
        })
        .unwrap_or(0)
}

/// The last double of field `number` (0 when absent).
pub fn double(f: &[(u32, Value)], number: u32) -> f64 {
    doubles(f, number).last().copied().unwrap_or(0.0)
}

/// Every embedded message of field `number`.
pub fn messages<'a>(f: &[(u32, Value<'a>)], number: u32) -> Vec<&'a [u8]> {
    f.iter()
        .filter_map(|(n, v)| match v {
            Value::Bytes(b) if *n == number => Some(*b),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_encoded_fields_decode_packed_and_unpacked() {
        // Field 1 varint 300, field 2 double 1.5, field 3 packed doubles [2, -0], field 4
        // float 0.25, field 5 packed floats [1, 2], field 3 once more unpacked (appended).
        let mut b = vec![0x08, 0xac, 0x02, 0x11];
        b.extend_from_slice(&1.5f64.to_le_bytes());
        b.extend_from_slice(&[0x1a, 16]);
        b.extend_from_slice(&2.0f64.to_le_bytes());
        b.extend_from_slice(&(-0.0f64).to_le_bytes());
        b.push(0x25);
        b.extend_from_slice(&0.25f32.to_le_bytes());
        b.extend_from_slice(&[0x2a, 8]);
        b.extend_from_slice(&1.0f32.to_le_bytes());
        b.extend_from_slice(&2.0f32.to_le_bytes());
        b.push(0x19);
        b.extend_from_slice(&7.0f64.to_le_bytes());
        let f = fields(&b).unwrap();
        assert_eq!(uint(&f, 1), 300);
        assert_eq!(double(&f, 2), 1.5);
        assert_eq!(doubles(&f, 3), vec![2.0, -0.0, 7.0]);
        assert_eq!(floats(&f, 4), vec![0.25]);
        assert_eq!(floats(&f, 5), vec![1.0, 2.0]);
        assert!(fields(&b[..b.len() - 1]).is_err(), "a cut message is an error");
    }
}
