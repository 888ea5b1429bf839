<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/rough_conductor.xml in Mitsuba 3 syntax. -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="6"/>
		<boolean name="hide_emitters" value="false"/>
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
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughconductor">
			<string name="distribution" value="ggx"/>
			<float name="alpha_u" value="0.05"/>
			<float name="alpha_v" value="0.3"/>
			<string name="material" value="Au"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="conductor">
			<string name="material" value="Cu"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.4, 0.4, 0.45"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="1" y="2.5" z="1.5"/>
		<float name="radius" value="0.3"/>
		<!-- 0.6 gave every shape the grey default BSDF; Mitsuba 3 gives an emitting one a black one -->
		<bsdf type="diffuse"/>
		<emitter type="area">
			<rgb name="radiance" value="12"/>
		</emitter>
	</shape>

	<emitter type="constant">
		<rgb name="radiance" value="0.1"/>
	</emitter>
</scene>
