<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/glass_sphere.xml in Mitsuba 3 syntax. -->
<scene version="3.0.0">
	<integrator type="bdpt">
		<integer name="max_depth" value="8"/>
		<integer name="rr_depth" value="5"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="35"/>
		<string name="fov_axis" value="x"/>
		<transform name="to_world">
			<lookat origin="0, 1.2, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<string name="file_format" value="openexr"/>
			<string name="pixel_format" value="rgb"/>
			<string name="component_format" value="float32"/>
			<boolean name="sample_border" value="false"/>
			<boolean name="banner" value="false"/>
			<rfilter type="gaussian">
				<float name="stddev" value="0.5"/>
			</rfilter>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="0" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="dielectric">
			<float name="int_ior" value="1.5"/>
			<string name="ext_ior" value="air"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="4"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.5"/>
		</bsdf>
	</shape>

	<emitter type="point">
		<point name="position" x="1" y="3" z="1"/>
		<rgb name="intensity" value="10"/>
	</emitter>

	<emitter type="envmap">
		<string name="filename" value="../../../reference/textures/rgb.hdr"/>
		<float name="scale" value="0.5"/>
		<transform name="to_world">
			<rotate y="1" angle="30"/>
		</transform>
	</emitter>
</scene>
