<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/ldr_blackbody.xml in Mitsuba 3 syntax: the film an hdrfilm without the tonemapping
     (caustic writes radiance), the blackbody as its RGB
     (Planck's radiance through the CIE curves, to the last digit of an f32). -->
<scene version="3.0.0">
	<integrator type="sppm">
		<integer name="max_depth" value="5"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="0" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<scale value="0.5"/>
			<rotate x="1" angle="90"/>
			<translate y="2.5"/>
		</transform>
		<!-- 0.6 gave every shape the grey default BSDF; Mitsuba 3 gives an emitting one a black one -->
		<bsdf type="diffuse"/>
		<emitter type="area">
			<rgb name="radiance" value="9.207361, 6.6934385, 4.6216674"/>
		</emitter>
	</shape>
</scene>
