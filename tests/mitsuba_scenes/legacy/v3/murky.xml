<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/murky.xml in Mitsuba 3 syntax. -->
<scene version="3.0.0">
	<integrator type="volpath">
		<integer name="max_depth" value="8"/>
	</integrator>

	<medium type="homogeneous" id="haze">
		<rgb name="sigma_t" value="0.05"/>
		<rgb name="albedo" value="0.9"/>
	</medium>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<ref name="exterior" id="haze"/>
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
		<bsdf type="dielectric">
			<string name="int_ior" value="water"/>
		</bsdf>
		<medium type="homogeneous" name="interior">
			<rgb name="sigma_t" value="0.5, 0.75, 1"/>
			<rgb name="albedo" value="0.8, 0.7, 0.6"/>
			<float name="scale" value="2"/>
			<phase type="hg">
				<float name="g" value="0.6"/>
			</phase>
		</medium>
		<ref name="exterior" id="haze"/>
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
			<translate x="0" y="2.5" z="0.5"/>
		</transform>
		<!-- 0.6 gave every shape the grey default BSDF; Mitsuba 3 gives an emitting one a black one -->
		<bsdf type="diffuse"/>
		<emitter type="area">
			<rgb name="radiance" value="10"/>
		</emitter>
	</shape>
</scene>
