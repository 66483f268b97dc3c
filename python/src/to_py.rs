//! A serde serializer into Python objects: the object `json.loads` gives of the value's
//! JSON (objects as dicts, sequences and fixed arrays as lists, None as None), with
//! every key a cached, interned string, so one throw's document costs a few
//! allocations rather than one per key.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use pyo3::IntoPyObjectExt;
use serde::ser::{self, Serialize};
use std::cell::RefCell;
use std::sync::Mutex;

/// Key strings already made (the keys of a document are few and always the same),
/// found by the address of the key's text and checked by its content: serde's keys are
/// `&'static str`, so one key has one address (a key at another address only takes
/// another entry).
#[derive(Default)]
pub struct Keys(Mutex<Vec<Key>>);

/// A cached key: the address of its text, the text, the Python string.
type Key = (usize, Box<str>, Py<PyString>);

/// How many keys are kept at most (a document has a few dozen).
const MAX_KEYS: usize = 1024;

/// The cache while one value is converted (locked once for the whole value).
struct Cache<'a>(RefCell<&'a mut Vec<Key>>);

impl Cache<'_> {
    fn get<'py>(&self, py: Python<'py>, k: &str) -> Bound<'py, PyString> {
        // the address finds the entry fast; the text must match too (a key that is not
        // static may share an address with an earlier one)
        let at = k.as_ptr() as usize;
        let mut m = self.0.borrow_mut();
        if let Some((_, _, s)) = m.iter().find(|(p, t, _)| *p == at && **t == *k) {
            return s.bind(py).clone();
        }
        let s = PyString::intern(py, k);
        if m.len() < MAX_KEYS {
            m.push((at, k.into(), s.clone().unbind()));
        }
        s
    }
}

/// A failure to convert (a serializer's error, or Python's).
#[derive(Debug)]
pub struct Error(pub String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl ser::Error for Error {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Error(e.to_string())
    }
}

/// `value` as a Python object.
pub fn to_py<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    keys: &Keys,
    value: &T,
) -> Result<Bound<'py, PyAny>, Error> {
    let mut guard = keys.0.lock().unwrap_or_else(|e| e.into_inner());
    let cache = Cache(RefCell::new(&mut guard));
    value.serialize(Ser {
        py,
        keys: &cache,
        key: false,
    })
}

#[derive(Clone, Copy)]
struct Ser<'py, 'k> {
    py: Python<'py>,
    keys: &'k Cache<'k>,
    /// Serializing a map key: a string comes from the cache.
    key: bool,
}

/// A list being filled.
struct Seq<'py, 'k> {
    ser: Ser<'py, 'k>,
    items: Vec<Bound<'py, PyAny>>,
    /// The enum variant it is the content of ({variant: [...]} in JSON).
    variant: Option<&'static str>,
}

/// A dict being filled (and the key of a map entry whose value comes next).
struct Map<'py, 'k> {
    ser: Ser<'py, 'k>,
    dict: Bound<'py, PyDict>,
    key: Option<Bound<'py, PyAny>>,
    /// The enum variant it is the content of ({variant: {...}} in JSON).
    variant: Option<&'static str>,
}

type R<'py> = Result<Bound<'py, PyAny>, Error>;

impl<'py, 'k> Ser<'py, 'k> {
    fn any<T: IntoPyObject<'py>>(self, v: T) -> R<'py> {
        v.into_bound_py_any(self.py).map_err(Error::from)
    }

    fn map(self) -> Map<'py, 'k> {
        Map {
            ser: self,
            dict: PyDict::new(self.py),
            key: None,
            variant: None,
        }
    }
}

impl<'py, 'k> ser::Serializer for Ser<'py, 'k> {
    type Ok = Bound<'py, PyAny>;
    type Error = Error;
    type SerializeSeq = Seq<'py, 'k>;
    type SerializeTuple = Seq<'py, 'k>;
    type SerializeTupleStruct = Seq<'py, 'k>;
    type SerializeTupleVariant = Seq<'py, 'k>;
    type SerializeMap = Map<'py, 'k>;
    type SerializeStruct = Map<'py, 'k>;
    type SerializeStructVariant = Map<'py, 'k>;

    fn serialize_bool(self, v: bool) -> R<'py> {
        self.any(v)
    }
    fn serialize_i8(self, v: i8) -> R<'py> {
        self.any(v)
    }
    fn serialize_i16(self, v: i16) -> R<'py> {
        self.any(v)
    }
    fn serialize_i32(self, v: i32) -> R<'py> {
        self.any(v)
    }
    fn serialize_i64(self, v: i64) -> R<'py> {
        self.any(v)
    }
    fn serialize_i128(self, v: i128) -> R<'py> {
        self.any(v)
    }
    fn serialize_u8(self, v: u8) -> R<'py> {
        self.any(v)
    }
    fn serialize_u16(self, v: u16) -> R<'py> {
        self.any(v)
    }
    fn serialize_u32(self, v: u32) -> R<'py> {
        self.any(v)
    }
    fn serialize_u64(self, v: u64) -> R<'py> {
        self.any(v)
    }
    fn serialize_u128(self, v: u128) -> R<'py> {
        self.any(v)
    }
    fn serialize_f32(self, v: f32) -> R<'py> {
        self.serialize_f64(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> R<'py> {
        // JSON has no NaN or infinity: serde_json writes them as null
        if v.is_finite() {
            self.any(v)
        } else {
            Ok(self.py.None().into_bound(self.py))
        }
    }
    fn serialize_char(self, v: char) -> R<'py> {
        self.any(v.to_string())
    }
    fn serialize_str(self, v: &str) -> R<'py> {
        if self.key {
            return Ok(self.keys.get(self.py, v).into_any());
        }
        self.any(v)
    }
    fn serialize_bytes(self, v: &[u8]) -> R<'py> {
        self.any(v.to_vec())
    }
    fn serialize_none(self) -> R<'py> {
        Ok(self.py.None().into_bound(self.py))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> R<'py> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> R<'py> {
        self.serialize_none()
    }
    fn serialize_unit_struct(self, _name: &'static str) -> R<'py> {
        self.serialize_none()
    }
    fn serialize_unit_variant(self, _n: &'static str, _i: u32, variant: &'static str) -> R<'py> {
        Ok(self.keys.get(self.py, variant).into_any())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _n: &'static str, v: &T) -> R<'py> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        value: &T,
    ) -> R<'py> {
        let d = PyDict::new(self.py);
        d.set_item(self.keys.get(self.py, variant), value.serialize(self)?)?;
        Ok(d.into_any())
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Seq<'py, 'k>, Error> {
        Ok(Seq {
            ser: self,
            items: Vec::with_capacity(len.unwrap_or(0).min(1 << 16)),
            variant: None,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<Seq<'py, 'k>, Error> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _n: &'static str, len: usize) -> Result<Seq<'py, 'k>, Error> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<Seq<'py, 'k>, Error> {
        let mut s = self.serialize_seq(Some(len))?;
        s.variant = Some(variant);
        Ok(s)
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Map<'py, 'k>, Error> {
        Ok(self.map())
    }
    fn serialize_struct(self, _n: &'static str, _len: usize) -> Result<Map<'py, 'k>, Error> {
        Ok(self.map())
    }
    fn serialize_struct_variant(
        self,
        _n: &'static str,
        _i: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Map<'py, 'k>, Error> {
        let mut m = self.map();
        m.variant = Some(variant);
        Ok(m)
    }
}

impl<'py> Seq<'py, '_> {
    fn push<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        self.items.push(v.serialize(self.ser)?);
        Ok(())
    }
    fn list(self) -> R<'py> {
        let list = PyList::new(self.ser.py, self.items)?.into_any();
        wrap(self.ser, self.variant, list)
    }
}

macro_rules! seq_impl {
    ($trait:ident, $method:ident) => {
        impl<'py, 'k> ser::$trait for Seq<'py, 'k> {
            type Ok = Bound<'py, PyAny>;
            type Error = Error;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
                self.push(v)
            }
            fn end(self) -> R<'py> {
                self.list()
            }
        }
    };
}
seq_impl!(SerializeSeq, serialize_element);
seq_impl!(SerializeTuple, serialize_element);
seq_impl!(SerializeTupleStruct, serialize_field);
seq_impl!(SerializeTupleVariant, serialize_field);

impl<'py> Map<'py, '_> {
    /// The dict (as `{variant: dict}` for an enum variant's fields).
    fn finish(self) -> R<'py> {
        wrap(self.ser, self.variant, self.dict.into_any())
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &str, v: &T) -> Result<(), Error> {
        let k = self.ser.keys.get(self.ser.py, key);
        self.dict.set_item(k, v.serialize(self.ser)?)?;
        Ok(())
    }
}

impl<'py, 'k> ser::SerializeMap for Map<'py, 'k> {
    type Ok = Bound<'py, PyAny>;
    type Error = Error;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Error> {
        // JSON keys are strings: a number key is written as its text
        let k = key.serialize(Ser {
            key: true,
            ..self.ser
        })?;
        self.key = Some(if k.is_instance_of::<PyString>() {
            k
        } else {
            k.str()?.into_any()
        });
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        let k = self
            .key
            .take()
            .ok_or_else(|| Error("a map value without its key".into()))?;
        self.dict.set_item(k, v.serialize(self.ser)?)?;
        Ok(())
    }
    fn end(self) -> R<'py> {
        self.finish()
    }
}

macro_rules! struct_impl {
    ($trait:ident) => {
        impl<'py, 'k> ser::$trait for Map<'py, 'k> {
            type Ok = Bound<'py, PyAny>;
            type Error = Error;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> Result<(), Error> {
                self.field(key, v)
            }
            fn end(self) -> R<'py> {
                self.finish()
            }
        }
    };
}
struct_impl!(SerializeStruct);
struct_impl!(SerializeStructVariant);

/// `{variant: content}` for an enum variant's content, else the content.
fn wrap<'py>(
    ser: Ser<'py, '_>,
    variant: Option<&'static str>,
    content: Bound<'py, PyAny>,
) -> R<'py> {
    match variant {
        Some(v) => {
            let d = PyDict::new(ser.py);
            d.set_item(ser.keys.get(ser.py, v), content)?;
            Ok(d.into_any())
        }
        None => Ok(content),
    }
}
