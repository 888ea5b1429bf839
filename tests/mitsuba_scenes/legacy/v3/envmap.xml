<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/envmap.xml in Mitsuba 3 syntax (Ashikhmin–Shirley read as Beckmann). -->
<scene version="3.0.0">
	<integrator type="photonmapper">
		<integer name="max_depth" value="6"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 0.8, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="mitchell"/>
		</film>
	</sensor>

	<emitter type="envmap">
		<string name="filename" value="../../../reference/textures/rgb.hdr"/>
		<float name="scale" value="2"/>
		<transform name="to_world">
			<rotate y="1" angle="90"/>
		</transform>
	</emitter>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="conductor">
			<string name="material" value="none"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughdielectric">
			<string name="distribution" value="beckmann"/>
			<float name="alpha_u" value="0.1"/>
			<float name="alpha_v" value="0.3"/>
			<string name="int_ior" value="bk7"/>
			<string name="ext_ior" value="air"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>
</scene>
