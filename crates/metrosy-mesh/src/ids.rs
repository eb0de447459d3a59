//! Typed element handles and per-element data containers.

use std::fmt;
use std::marker::PhantomData;
use std::ops::{Index, IndexMut};

/// A handle to one kind of mesh element: a dense index below the element count.
pub trait ElementId: Copy + Eq + Ord + std::hash::Hash + fmt::Debug {
    /// Short name used in messages ("vertex", "face", …).
    const KIND: &'static str;
    /// The handle of the element with dense index `i`.
    fn from_index(i: usize) -> Self;
    /// The dense index of the element.
    fn index(self) -> usize;
}

macro_rules! element_id {
    ($(#[$doc:meta])* $name:ident, $kind:literal) => {
        $(#[$doc])*
        ///
        /// With the `serde` feature it serializes as its plain number.
        #[derive(Copy, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(transparent))]
        pub struct $name(pub u32);

        impl $name {
            /// The handle of the element with dense index `i`.
            ///
            /// # Panics
            /// If `i` does not fit in 32 bits (meshes are limited to `u32::MAX - 1` elements).
            #[inline]
            pub fn new(i: usize) -> Self {
                Self(u32::try_from(i).expect("element index exceeds u32"))
            }
            /// The dense index of the element.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl ElementId for $name {
            const KIND: &'static str = $kind;
            #[inline]
            fn from_index(i: usize) -> Self {
                Self::new(i)
            }
            #[inline]
            fn index(self) -> usize {
                self.0 as usize
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{}{}", &$kind[..1], self.0)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{} {}", $kind, self.0)
            }
        }
    };
}

element_id!(
    /// A vertex; numbered as in the input (file order).
    VertexId,
    "vertex"
);
element_id!(
    /// A halfedge. Halfedge `3f + i` of face `f` runs from its corner `i` to corner `i + 1`;
    /// boundary halfedges (no face) follow the `3F` face halfedges.
    HalfedgeId,
    "halfedge"
);
element_id!(
    /// An undirected edge, numbered in order of first appearance among the faces' halfedges.
    EdgeId,
    "edge"
);
element_id!(
    /// A triangle; numbered as in the input: face `i` is the `i`-th input triangle.
    FaceId,
    "face"
);

/// Dense data attached to every element of one kind, indexed by its typed handle.
#[derive(Clone, PartialEq)]
pub struct MeshData<K, T> {
    values: Vec<T>,
    _kind: PhantomData<fn(K) -> K>,
}

/// Data per vertex.
pub type VertexData<T> = MeshData<VertexId, T>;
/// Data per halfedge (boundary halfedges included).
pub type HalfedgeData<T> = MeshData<HalfedgeId, T>;
/// Data per edge.
pub type EdgeData<T> = MeshData<EdgeId, T>;
/// Data per face.
pub type FaceData<T> = MeshData<FaceId, T>;

impl<K: ElementId, T> MeshData<K, T> {
    /// Wraps one value per element, in index order.
    pub fn from_vec(values: Vec<T>) -> Self {
        Self { values, _kind: PhantomData }
    }
    /// `len` copies of `value`.
    pub fn filled(len: usize, value: T) -> Self
    where
        T: Clone,
    {
        Self::from_vec(vec![value; len])
    }
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.values.len()
    }
    /// Whether there are no elements.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
    /// The value of `id`, or `None` if it is out of range.
    pub fn get(&self, id: K) -> Option<&T> {
        self.values.get(id.index())
    }
    /// The values in index order.
    pub fn as_slice(&self) -> &[T] {
        &self.values
    }
    /// The values in index order, mutably.
    pub fn as_mut_slice(&mut self) -> &mut [T] {
        &mut self.values
    }
    /// Unwraps the values.
    pub fn into_vec(self) -> Vec<T> {
        self.values
    }
    /// `(handle, value)` pairs in index order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = (K, &T)> + '_ {
        self.values.iter().enumerate().map(|(i, v)| (K::from_index(i), v))
    }
    /// Applies `f` to every value.
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> MeshData<K, U> {
        MeshData::from_vec(self.values.iter().map(f).collect())
    }
}

impl<K: ElementId, T> Index<K> for MeshData<K, T> {
    type Output = T;
    #[inline]
    fn index(&self, id: K) -> &T {
        &self.values[id.index()]
    }
}

impl<K: ElementId, T> IndexMut<K> for MeshData<K, T> {
    #[inline]
    fn index_mut(&mut self, id: K) -> &mut T {
        &mut self.values[id.index()]
    }
}

impl<K: ElementId, T: fmt::Debug> fmt::Debug for MeshData<K, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}Data", K::KIND)?;
        f.debug_list().entries(self.values.iter()).finish()
    }
}

impl<K: ElementId, T> FromIterator<T> for MeshData<K, T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        Self::from_vec(iter.into_iter().collect())
    }
}
