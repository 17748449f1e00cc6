// drape-render: lit two-sided surfaces, a checkered ground, wireframe lines
// and a shadow map from one key light. All colours are linear; the target is
// an sRGB texture, which encodes on write.

struct Globals {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    // xyz: unit direction towards the key light; w: 1 when shadows are on.
    light: vec4<f32>,
    background: vec4<f32>,
    ground_a: vec4<f32>,
    ground_b: vec4<f32>,
    // x: shadow-map texel size in uv; y: checker cell [m];
    // z: normal offset of shadow lookups [m]; w: depth scale pulling lines forward.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;
@group(1) @binding(0) var shadow_map: texture_depth_2d;
@group(1) @binding(1) var shadow_sampler: sampler_comparison;

struct SurfaceIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) front: vec3<f32>,
    @location(3) back: vec3<f32>,
    // xy: coordinates in a ground plane [m]; zw: position relative to the
    // ground's half size (-1..1), for fading its edge.
    @location(4) ground: vec4<f32>,
    // 0: a plain surface; 1: a checkered ground.
    @location(5) material: u32,
};

struct SurfaceOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) front: vec3<f32>,
    @location(3) back: vec3<f32>,
    @location(4) ground: vec4<f32>,
    @location(5) @interpolate(flat) material: u32,
};

@vertex
fn vs_surface(v: SurfaceIn) -> SurfaceOut {
    var o: SurfaceOut;
    o.clip = g.view_proj * vec4<f32>(v.position, 1.0);
    o.world = v.position;
    o.normal = v.normal;
    o.front = v.front;
    o.back = v.back;
    o.ground = v.ground;
    o.material = v.material;
    return o;
}

// Fraction of the key light reaching `world` (1 lit, 0 shadowed), 3x3 PCF.
fn lit_fraction(world: vec3<f32>, n: vec3<f32>) -> f32 {
    if g.light.w < 0.5 {
        return 1.0;
    }
    let p = g.light_view_proj * vec4<f32>(world + n * g.params.z, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0 || ndc.z > 1.0 || ndc.z < 0.0 {
        return 1.0;
    }
    var sum = 0.0;
    for (var i = -1; i <= 1; i++) {
        for (var j = -1; j <= 1; j++) {
            let o = vec2<f32>(f32(i), f32(j)) * g.params.x;
            sum += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + o, ndc.z);
        }
    }
    return sum / 9.0;
}

@fragment
fn fs_surface(f: SurfaceOut, @builtin(front_facing) is_front: bool) -> @location(0) vec4<f32> {
    // Two-sided: the back of a triangle shows the back colour and is lit
    // through its flipped normal.
    var n = normalize(f.normal);
    var base = f.front;
    if !is_front {
        n = -n;
        base = f.back;
    }
    if f.material == 1u {
        let c = floor(f.ground.xy / g.params.y);
        let odd = (i32(c.x) + i32(c.y)) & 1;
        base = select(g.ground_a.rgb, g.ground_b.rgb, odd == 1);
    }
    let l = g.light.xyz;
    let key = max(dot(n, l), 0.0) * lit_fraction(f.world, n);
    // A hemisphere ambient term: brighter facing up (the sky) than down.
    let ambient = 0.27 + 0.18 * (0.5 + 0.5 * n.y);
    var colour = base * (ambient + 0.75 * key);
    if f.material == 1u {
        let r = length(f.ground.zw);
        colour = mix(colour, g.background.rgb, smoothstep(0.55, 1.0, r));
    }
    return vec4<f32>(colour, 1.0);
}

// Depth from the key light: only the position matters.
@vertex
fn vs_shadow(v: SurfaceIn) -> @builtin(position) vec4<f32> {
    return g.light_view_proj * vec4<f32>(v.position, 1.0);
}

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) colour: vec3<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec3<f32>,
};

@vertex
fn vs_line(v: LineIn) -> LineOut {
    var o: LineOut;
    var c = g.view_proj * vec4<f32>(v.position, 1.0);
    // Reversed depth (1 near, 0 far): scaling z up moves the line a little
    // towards the eye, so it wins over the surface it lies on.
    c.z = min(c.z * g.params.w, c.w);
    o.clip = c;
    o.colour = v.colour;
    return o;
}

@fragment
fn fs_line(f: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(f.colour, 1.0);
}
