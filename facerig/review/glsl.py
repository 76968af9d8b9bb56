"""GLSL of the review renderer: a tangent-space normal-mapped surface under directional
lights and, optionally, an environment's diffuse light.

The pixel shader rebuilds the frame as MikkTSpace bakers expect: the interpolated vertex
normal and tangent are not renormalised, the bitangent is ``w * cross(N, T)``, and only the
perturbed normal is normalised. The environment's irradiance is Ramamoorthi and Hanrahan's
``(n, 1)^T M (n, 1)`` per channel at that normal (:mod:`facerig.review.environment`),
divided by pi (Lambert) and clamped at 0. Colour textures hold linear light; the output is
encoded to sRGB once, here. Triangles drawn ``u_plain`` (eyes, teeth, parts in other UV
tiles) read neither map: the vertex normal and one constant albedo.
"""

from __future__ import annotations

__all__ = ["VERTEX", "FRAGMENT", "MODES"]

#: What the fragment shader shows: the lit surface, or the normal map's encoded colour.
MODES = {"shaded": 0, "normals": 1, "flat": 2}

VERTEX = """
#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_model_view;
uniform mat4 u_projection;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv;
void main() {
    mat3 rotation = mat3(u_model_view);
    v_normal = rotation * a_normal;
    v_tangent = vec4(rotation * a_tangent.xyz, a_tangent.w);
    v_uv = a_uv;
    gl_Position = u_projection * u_model_view * vec4(a_position, 1.0);
}
"""

FRAGMENT = """
#version 330 core
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv;
uniform sampler2D u_normal_map;
uniform sampler2D u_albedo_map;
uniform int u_mode;
uniform int u_light_count;
uniform vec3 u_light_towards[4];
uniform vec3 u_light_radiance[4];
uniform float u_ambient;
uniform int u_has_environment;
uniform mat4 u_environment[3];
uniform float u_specular;
uniform float u_shininess;
uniform vec4 u_flat_colour;
uniform int u_plain;
uniform vec3 u_plain_colour;
out vec4 colour;

vec3 srgb(vec3 linear) {
    linear = clamp(linear, 0.0, 1.0);
    return mix(linear * 12.92, 1.055 * pow(linear, vec3(1.0 / 2.4)) - 0.055,
               step(0.0031308, linear));
}

void main() {
    if (u_mode == 2) { colour = u_flat_colour; return; }
    vec3 texel = u_plain == 1 ? vec3(0.0, 0.0, 1.0) : texture(u_normal_map, v_uv).xyz;
    if (u_mode == 1) { colour = vec4(clamp(normalize(texel) * 0.5 + 0.5, 0.0, 1.0), 1.0); return; }
    vec3 bitangent = v_tangent.w * cross(v_normal, v_tangent.xyz);
    vec3 n = normalize(texel.x * v_tangent.xyz + texel.y * bitangent + texel.z * v_normal);
    vec3 albedo = u_plain == 1 ? u_plain_colour : texture(u_albedo_map, v_uv).rgb;
    vec3 diffuse = vec3(u_ambient);
    if (u_has_environment == 1) {
        vec4 n4 = vec4(n, 1.0);
        vec3 irradiance = vec3(dot(n4, u_environment[0] * n4), dot(n4, u_environment[1] * n4),
                               dot(n4, u_environment[2] * n4));
        diffuse += max(irradiance, 0.0) / 3.14159265;
    }
    vec3 highlight = vec3(0.0);
    for (int i = 0; i < u_light_count; ++i) {
        float lambert = max(dot(n, u_light_towards[i]), 0.0);
        diffuse += u_light_radiance[i] * lambert;
        vec3 half_vector = normalize(u_light_towards[i] + vec3(0.0, 0.0, 1.0));
        float facing = lambert > 0.0 ? 1.0 : 0.0;
        highlight += u_light_radiance[i] * facing * pow(max(dot(n, half_vector), 0.0), u_shininess);
    }
    colour = vec4(srgb(albedo * diffuse + u_specular * highlight), 1.0);
}
"""
