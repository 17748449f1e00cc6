//! [`RenderOptions`]: colours and what to draw.

/// A colour as 8-bit sRGB, as written in CSS or a paint program.
pub type Srgb = [u8; 3];

/// The two sides of a cloth: the front is the side its triangles wind
/// counter-clockwise around.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClothColours {
    pub front: Srgb,
    pub back: Srgb,
}

impl Default for ClothColours {
    /// A warm orange front and a cool blue back: easy to tell apart, and both
    /// far from the grey colliders and the pale background.
    fn default() -> Self {
        ClothColours { front: [232, 110, 52], back: [62, 120, 200] }
    }
}

/// How to draw a [`super::SceneView`].
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOptions {
    /// Colours of cloth i are `cloths[i % len]`. Default: one orange/blue pair.
    pub cloths: Vec<ClothColours>,
    /// Draw every cloth edge over the shading. Default off.
    pub wireframe: bool,
    /// Colour of the wireframe lines. Default near-black.
    pub wire: Srgb,
    /// Colour of bounded colliders (sphere, box, cylinder, capsule, mesh). Default light grey.
    pub collider: Srgb,
    /// The two colours of a plane collider's checkered ground. Default two pale greys.
    pub ground: [Srgb; 2],
    /// Clear colour. Default a pale blue-grey.
    pub background: Srgb,
    /// How far colliders are drawn inside their true surface [m]. A cloth
    /// resting on a collider lies on it only at its vertices; between them its
    /// flat triangles cut into a curved surface, and on a flat one the two
    /// fight over depth. Drawing the collider a little smaller hides both.
    /// Default `None`: a quarter of the cloth's mean edge length, which covers
    /// the cut of an edge of length L into any surface of radius ≥ L/2.
    pub collider_inset: Option<f32>,
    /// When the scene has no plane collider, draw a checkered floor just
    /// below the stage (its lowest point less 2 % of its size) to catch the
    /// shadow and show which way is down. A picture aid only: the cloth does
    /// not collide with it. Default on.
    pub floor: bool,
    /// A shadow from the key light (above) onto the ground, the colliders and
    /// the cloth itself. Default on.
    pub shadows: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            cloths: vec![ClothColours::default()],
            wireframe: false,
            wire: [20, 20, 24],
            collider: [185, 185, 190],
            ground: [[205, 205, 200], [232, 232, 228]],
            background: [226, 232, 240],
            collider_inset: None,
            floor: true,
            shadows: true,
        }
    }
}
